# io/jr3 (see its issue)
