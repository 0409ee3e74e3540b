// module collision: implementation lands with its issue
