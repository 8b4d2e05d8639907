strata: 1
name: e
nodes:
  x: {type: IsoBeuty}
  v: {type: Volume, dimz: [1, 2]}
  h: {type: FirstHit, volume: x.nope}
