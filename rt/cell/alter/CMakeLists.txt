# rt/cell/alter (VAL link issue)
