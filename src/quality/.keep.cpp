// module quality: implementation lands with its issue
