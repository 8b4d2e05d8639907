strata-jobs: 1
name: sweep
output: out
graphs: [../graphs/head.yaml, {path: g.yaml, name: g-hq, set: {beauty.diffuse_samples: 64}}]
set: {cam.elevation: 10}
size: 256x256
passes: 8
seed: per-item
vary:
  comp.layers[beauty.specular].gain: [0, 0.5, 1]
  surf.kd: {values: [0.7, [0.85, 0.9]], label: kd}
  seed: [1, 2]
