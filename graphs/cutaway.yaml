# The preview stack (graphs/preview.yaml's layers, its MRI head and forest light) with the skin
# opened over the brain: an inverted CutBox removes the top front of the head from the first
# surface only ('only: [0]'), so the brain (the second surface) stays whole and shows through.
# Caps on: where the cut passes through the skin's own material, the cut face is a surface with
# the skin's material and the box's normal (the hit.cap layer marks it for compositing). Light
# physical: the opening lets the forest's light in, so AO and the scattering layers brighten
# inside it. Move the cut with --set lid.min=[x, y, z] or key it in an animation.
strata: 1
name: cutaway
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.04], [0.45, 0.08], [1, 0.15]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: -90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 25, distance: 2.4}
  layers: {type: Surfaces, iso: [40, 80], kd: [0.85, 0.9], ks: [0.15, 0.1], shininess: [30, 10], kt: [0.8, 0.5], q: [8, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.55, 0.5]]}
  lid: {type: CutBox, min: [-0.1, 0.45, 0.6], max: [1.1, 1.1, 1.1], invert: true}
  opened: {type: Cutaway, volume: head, cuts: [{input: lid}], only: [0], surfaces: layers, light: physical, caps: true}
  hit: {type: FirstHit, volume: opened, camera: cam, surfaces: layers}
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
    path: cutaway.exr
    png: cutaway.png
    exposure: -1
    layers: [beauty.diffuse, beauty.specular, ao, sss, sss.attenuation, hit.cap, hit.depth, hit.normal]
