# A custom stack with two scattering layers: skin → grey matter, and skin → white matter, each
# with its own gain, over the beauty and AO of the skin.
strata: 1
name: layered
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.03], [0.45, 0.06], [1, 0.12]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/courtyard.exr, rotate: 180}
  cam: {type: Camera, width: 512, height: 512, azimuth: -40, elevation: 10, distance: 2.1}
  layers: {type: Surfaces, iso: [40, 80, 115], kd: [0.8, 0.9, 0.9], ks: [0.15, 0.1, 0.1], kt: [0.8, 0.6, 0.6], q: [8, 4, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.5, 0.45], [1, 0.9, 0.8]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: layers}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 16, specular_samples: 16}
  ao: {type: AmbientOcclusion, hit: hit, rays: 32, steps: 10}
  grey: {type: Scatter, hit: hit, environment: sky, transfer: tf, to: 1, primary: 4, secondary: 4}
  white: {type: FastScatter, hit: hit, environment: sky, transfer: tf, to: 2, primary: 8, miss: none}
  comp:
    type: Composite
    background: environment
    environment: sky
    camera: cam
    layers:
      - {input: beauty.diffuse, gain: 0.5}
      - {input: ao, mode: multiply}
      - {input: beauty.specular, gain: 0.5}
      - {input: grey, gain: [1, 0.6, 0.5]}
      - {input: white, gain: 0.6}
  out: {type: Output, image: comp, path: layered.exr, png: layered.png, exposure: -1, layers: [beauty.diffuse, ao, grey, white]}
