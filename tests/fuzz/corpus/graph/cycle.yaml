strata: 1
name: c
nodes:
  a: {type: Composite, layers: [b]}
  b: {type: Composite, layers: [a]}
