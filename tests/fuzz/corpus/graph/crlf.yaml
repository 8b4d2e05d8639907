strata: 1
name: w
nodes:
  cam: {type: Camera}
