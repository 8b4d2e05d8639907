# A hand-written graph.
strata: 1
name: hand   # the name

nodes:
  # resources
  vol:  {type: Volume, procedural: sphere, dims: [16, 16, 16]}
  sky:  {type: Environment, kind: uniform, color: [1, 1, 1]}   # a furnace
  cam:  {type: Camera,   width: 32, height: 32}
  surf:
    type: Surfaces
    iso:
      - 0.5
    kd: 0.8     # albedo
  hit: {surfaces: surf, volume: vol, camera: cam, type: FirstHit}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4}
  comp:
    type: Composite
    layers:
      - {input: beauty.diffuse, gain: 0.5}   # half
      - beauty.specular
      - input: hit.mask
        mode: multiply
  out: {type: Output, image: comp, path: "o.exr"}
editor:
  positions: {vol: [0, 0], cam: [0, 120]}
