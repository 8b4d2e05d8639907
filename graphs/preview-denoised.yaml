# The preview stack (graphs/preview.yaml) with every stochastic layer denoised: one pass of it
# is closer to the converged preview than 32 passes of the undenoised one, in about a
# fourteenth of their time at 128² on llvmpipe (docs/denoising.md; `bash scripts/bench-denoise.sh`). Each
# layer has its own Denoise, so the Composite still re-balances them without re-running
# anything upstream. The estimators trade the paper's random vectors for R2 sequences and
# IsoBeauty's for importance sampling; each filter's settings were chosen per layer at 128².
strata: 1
name: preview-denoised
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.04], [0.45, 0.08], [1, 0.15]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: -90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 2, distance: 2.1}
  layers: {type: Surfaces, iso: [40, 80], kd: [0.85, 0.9], ks: [0.15, 0.1], shininess: [30, 10], kt: [0.8, 0.5], q: [8, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.55, 0.5]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: layers}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 32, specular_samples: 32, sampler: importance, random: r2}
  ao: {type: AmbientOcclusion, hit: hit, rays: 64, steps: 10, random: r2}
  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 8, secondary: 2, random: r2}
  # Diffuse light follows the normals slowly: a wide filter with the albedo divided out.
  diffuse_dn: {type: Denoise, layer: beauty.diffuse, hit: hit, albedo: hit.albedo, iterations: 4, sigma_normal: 16, sigma_luminance: 16}
  # The view-dependent lobe: normals kept apart more, luminance differences respected more.
  specular_dn: {type: Denoise, layer: beauty.specular, hit: hit, iterations: 4, sigma_normal: 64, sigma_luminance: 4}
  ao_dn: {type: Denoise, layer: ao, hit: hit, iterations: 4, sigma_normal: 32, sigma_luminance: 4}
  # Scatter's variance comes from the spread between passes (from the fourth): at one pass the
  # filter estimates it from the neighbourhood,
  # and clamps the rare paths that reach the sun to 10 σ above their neighbours (at 128² this
  # halves the spread between seeds for a little bias: docs/denoising.md).
  sss_dn: {type: Denoise, layer: sss, hit: hit, iterations: 4, sigma_normal: 32, sigma_luminance: 16, firefly: 10}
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
