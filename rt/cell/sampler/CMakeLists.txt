# rt/cell/sampler (JR3 issue)
