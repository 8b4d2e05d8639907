# An analytic scene that needs no data files: a procedural sphere under a gradient sky.
strata: 1
name: sphere
nodes:
  ball: {type: Volume, procedural: sphere, dims: [64, 64, 64]}
  sky: {type: Environment, kind: gradient}
  cam: {type: Camera, width: 256, height: 256, azimuth: 30, elevation: 20, distance: 1.6}
  surf: {type: Surfaces, iso: [0.5], kd: 0.8, ks: 0.4, shininess: 60, color: [[0.9, 0.5, 0.3]]}
  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 32, specular_samples: 32}
  comp:
    type: Composite
    background: environment
    environment: sky
    camera: cam
    layers:
      - {input: beauty.diffuse}
      - {input: beauty.specular}
  out:
    type: Output
    image: comp
    path: sphere.exr
    png: sphere.png
    layers: [beauty.diffuse, beauty.specular, hit.depth, hit.normal, hit.mask]
