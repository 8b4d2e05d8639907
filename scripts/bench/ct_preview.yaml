# The paper's kind of data: the UNC CT head (../shared/data/ct, never committed), resampled to
# 512³ as in the paper's Table 1; skin first, bone second. Preview sample counts.
strata: 1
name: ct_preview
nodes:
  ct: {type: Volume, path: ../../../shared/data/ct/cthead_256x256x113_uint16_be.raw.gz, dims: [256, 256, 113], voxel: uint16, endian: big, spacing: [1, 1, 2], flip: [0, 1, 1], resample: [512, 512, 512]}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.15, 0], [0.3, 0.03], [0.45, 0.1], [1, 0.3]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: 180}  # lit as before the map layout was fixed
  cam: {type: Camera, width: 512, height: 512, azimuth: 30, elevation: 10, distance: 2.1}
  layers: {type: Surfaces, iso: [600, 1500], kd: [0.85, 0.9], ks: [0.15, 0.2], shininess: [30, 20], kt: [0.8, 0.5], q: [8, 4]}
  hit: {type: FirstHit, volume: ct, camera: cam, surfaces: layers}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 8, specular_samples: 16}
  ao: {type: AmbientOcclusion, hit: hit, rays: 32, steps: 10}
  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 4, secondary: 4}
  comp:
    type: Composite
    layers:
      - {input: beauty.diffuse}
      - {input: ao, mode: multiply}
      - {input: beauty.specular}
      - {input: sss}
  out: {type: Output, image: comp, path: ct_preview.exr, png: ct_preview.png}
