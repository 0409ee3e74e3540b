// module sim: implementation lands with its issue
