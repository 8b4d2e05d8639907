strata: 1
name: spin
nodes:
  ball: {type: Volume, procedural: sphere, dims: [16, 16, 16]}
  sky: {type: Environment, kind: gradient}
  cam: {type: Camera, width: 16, height: 16, elevation: 20}
  surf: {type: Surfaces, iso: [0.5]}
  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}
  beauty: {type: IsoBeauty, hit: hit, environment: sky}
  comp: {type: Composite, layers: [{input: beauty.diffuse}, {input: beauty.specular}]}
  out: {type: Output, image: comp, path: spin.exr}
animation:
  reuse: {history: 8, warmup: 2}
  frames: [1, 24]
  fps: 25
  tracks:
    cam.azimuth: [[1, 0, linear], [24, 90]]
    cam.elevation: [[1, 0, catmull-rom], [8, 30, catmull-rom, in-out], [16, 30], [24, 10]]
    cam.target:
      - {frame: 1, value: [0, 0, 0], interp: bezier, ease: out}
      - {frame: 24, value: [0, 0, 0.1]}
    comp.layers[beauty.specular].gain: [[1, 1, constant], [12, 0.5]]
