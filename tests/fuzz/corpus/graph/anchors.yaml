strata: 1
name: a
nodes:
  cam: &c {type: Camera, width: 8}
  cam2: *c
