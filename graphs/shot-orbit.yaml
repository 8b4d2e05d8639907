# A shot to start from (strata render graphs/shot-orbit.yaml --shot): the preview stack on the
# MRI head, the camera orbiting 60 degrees while it rises 10, and the scattering layer fading
# in over the first second. Two seconds at 24 fps; each frame is shot-orbit.NNNN.exr.
strata: 1
name: shot-orbit
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.04], [0.45, 0.08], [1, 0.15]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: -90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 2, distance: 2.1}
  layers: {type: Surfaces, iso: [40, 80], kd: [0.85, 0.9], ks: [0.15, 0.1], shininess: [30, 10], kt: [0.8, 0.5], q: [8, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.55, 0.5]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: layers}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 8, specular_samples: 16}
  ao: {type: AmbientOcclusion, hit: hit, rays: 32, steps: 10}
  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 4, secondary: 4}
  comp:
    type: Composite
    background: environment
    environment: sky
    camera: cam
    layers:
      - {input: beauty.diffuse, gain: 0.6}
      - {input: ao, mode: multiply}
      - {input: beauty.specular, gain: 0.6}
      - {input: sss, gain: 0.8}
  out:
    type: Output
    image: comp
    path: shot-orbit.exr
    png: shot-orbit.png
    exposure: -1
    layers: [beauty.diffuse, beauty.specular, ao, sss, sss.attenuation, hit.depth, hit.normal]
animation:
  frames: [1, 48]
  fps: 24
  tracks:
    cam.azimuth: [[1, 35], [48, 95]]
    cam.elevation: [[1, 2], [48, 12]]
    comp.layers[sss].gain: [[1, 0, linear], [24, 0.8]]
