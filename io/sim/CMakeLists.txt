# io/sim (see its issue)
