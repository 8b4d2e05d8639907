# The preview stack (graphs/preview.yaml) with every stochastic layer denoised: one frame of it
# is meant to be as close to the converged preview as 32 frames of the undenoised one, in a
# sixteenth of their time (README, "Denoised layers"). Each layer keeps its own Denoise, so the
# Composite still re-balances them without re-running anything upstream.
strata: 1
name: preview-denoised
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.04], [0.45, 0.08], [1, 0.15]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: 90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 2, distance: 2.1}
  layers: {type: Surfaces, iso: [40, 80], kd: [0.85, 0.9], ks: [0.15, 0.1], shininess: [30, 10], kt: [0.8, 0.5], q: [8, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.55, 0.5]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: layers}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 8, specular_samples: 16}
  ao: {type: AmbientOcclusion, hit: hit, rays: 32, steps: 10}
  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 4, secondary: 4}
  diffuse_dn: {type: Denoise, layer: beauty.diffuse, hit: hit, albedo: hit.albedo}
  specular_dn: {type: Denoise, layer: beauty.specular, hit: hit, iterations: 3}
  ao_dn: {type: Denoise, layer: ao, hit: hit}
  sss_dn: {type: Denoise, layer: sss, hit: hit}
  comp:
    type: Composite
    background: environment
    environment: sky
    camera: cam
    layers:
      - {input: diffuse_dn, gain: 0.6}
      - {input: ao_dn, mode: multiply}
      - {input: specular_dn, gain: 0.6}
      - {input: sss_dn, gain: 0.8}
  out:
    type: Output
    image: comp
    path: preview-denoised.exr
    png: preview-denoised.png
    exposure: -1
    layers: [beauty.diffuse, diffuse_dn, beauty.specular, specular_dn, ao, ao_dn, sss, sss_dn, hit.depth, hit.normal]
