# final.yaml's scene and layers with the scattering estimator that reaches its Scatter error
# soonest (issue 9; measured by scripts/bench-scatter.sh, docs/performance.md, "Scatter at a tenth of its
# cost"): the way out read from a LightCache (built once, kept across orbits, gains and passes)
# instead of traced; the paper's lobe for the first leg, MIS of the light with the lobe for the
# rays that see the sky straight through the skin (where the forest's sun made final.yaml's
# fireflies), R2 numbers, 8 primary rays instead of 64 x 16. Of the variants measured on the MRI
# head at 512² and the CT head at 256², the one that reaches the paper's error soonest on both.
# The cache is a bias the user accepts: accumulation passes converge to the cache's answer, not
# to final.yaml's (drop the light_cache link and set secondary: 2 for a traced way out by MIS).
strata: 1
name: final-fast
nodes:
  head: {type: Volume, path: /usr/share/mricron/templates/ch2.nii.gz}
  tf: {type: TransferFunction, opacity: [[0, 0], [0.12, 0], [0.2, 0.04], [0.45, 0.08], [1, 0.15]]}
  sky: {type: Environment, path: /usr/share/blender/datafiles/studiolights/world/forest.exr, rotate: -90}
  cam: {type: Camera, width: 512, height: 512, azimuth: 35, elevation: 2, distance: 2.1}
  layers: {type: Surfaces, iso: [40, 80], kd: [0.85, 0.9], ks: [0.15, 0.1], shininess: [30, 10], kt: [0.8, 0.5], q: [8, 4], color: [[0.92, 0.64, 0.52], [0.95, 0.55, 0.5]]}
  hit: {type: FirstHit, volume: head, camera: cam, surfaces: layers}
  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 64, specular_samples: 128}
  ao: {type: AmbientOcclusion, hit: hit, rays: 128, steps: 20, step_length: 2}
  sss_cache: {type: LightCache, volume: head, transfer: tf, environment: sky, resolution: 24, directions: 64, step: 2}
  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, light_cache: sss_cache, primary: 8, sampler: mis, random: r2}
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
    path: final-fast.exr
    png: final-fast.png
    exposure: -1
    layers: [beauty.diffuse, beauty.specular, ao, sss, sss.attenuation, hit.depth, hit.normal]
