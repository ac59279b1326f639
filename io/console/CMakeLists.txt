# io/console (see its issue)
