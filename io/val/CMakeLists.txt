# io/val (see its issue)
