# A shot to start from (strata render graphs/shot-orbit.yaml --shot): the MRI head, the camera
# orbiting 60 degrees while it rises 10, and the scattering layer fading in over the first
# second; two seconds at 24 fps, each frame shot-orbit.NNNN.exr and an MP4 of the PNGs. The
# stack is graphs/preview-denoised.yaml's passes with MIS and filters of their own, and each
# frame carries the layers' estimates of the frames before it (reuse along the shot): the
# README's flicker table measured these defaults against the preview's, frame by frame and
# frame to frame (docs/shots.md).
strata: 1
name: shot-orbit
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.04], [0.45, 0.08], [1, 0.15]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: -90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 2, distance: 2.1}
  layers: {type: Surfaces, iso: [40, 80], kd: [0.85, 0.9], ks: [0.15, 0.1], shininess: [30, 10], kt: [0.8, 0.5], q: [8, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.55, 0.5]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: layers}
  # MIS for the light (the sun of the forest map sampled where it is, not found by chance: a
  # found sun is a firefly that reuse would carry for frames). The view-dependent layers
  # (specular, scattering) carry one pass of history from frame to frame (view_history: 1),
  # the diffuse the shot's two: more lags the highlights behind the view and drifts the
  # layers' means, and blurs (the flicker table and docs/shots.md).
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 32, specular_samples: 32, sampler: mis, random: r2, view_history: 1}
  # AO starts over on every frame along the shot (view_history: 0): its filter takes out the
  # noise, and carried from frame to frame it blurs more than it gains (the flicker table).
  ao: {type: AmbientOcclusion, hit: hit, rays: 64, steps: 10, random: r2, view_history: 0}
  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 8, secondary: 2, sampler: mis, random: r2, view_history: 1}
  # Each layer's filter keeps to its own surface (sigma_normal 128–256, against 16–64 in
  # preview-denoised.yaml): a frame that holds its history needs less of the neighbourhood,
  # and each wider filter measured a larger error than it took out (docs/shots.md).
  diffuse_dn: {type: Denoise, layer: beauty.diffuse, hit: hit, albedo: hit.albedo, iterations: 4, sigma_normal: 128, sigma_luminance: 4}
  specular_dn: {type: Denoise, layer: beauty.specular, hit: hit, iterations: 4, sigma_normal: 256, sigma_luminance: 4}
  ao_dn: {type: Denoise, layer: ao, hit: hit, iterations: 4, sigma_normal: 128, sigma_luminance: 4}
  sss_dn: {type: Denoise, layer: sss, hit: hit, iterations: 4, sigma_normal: 128, sigma_luminance: 16, firefly: 10}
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
    path: shot-orbit.exr
    png: shot-orbit.png
    exposure: -1
    layers: [diffuse_dn, specular_dn, ao_dn, sss_dn, beauty.diffuse, beauty.specular, ao, sss, hit.depth, hit.normal]
animation:
  frames: [1, 48]
  fps: 24
  # Reuse along the shot: 2 passes of history from frame to frame; a range that starts inside
  # the shot (a shard) renders the 4 frames before it first (as good as 8 in the flicker
  # table; strata render --reuse / --warmup and a jobs file's shot: {reuse, warmup} override).
  reuse: {history: 2, warmup: 4}
  tracks:
    cam.azimuth: [[1, 35], [48, 95]]
    cam.elevation: [[1, 2], [48, 12]]
    comp.layers[sss_dn].gain: [[1, 0, linear], [24, 0.8]]
