// module hand: implementation lands with its issue
