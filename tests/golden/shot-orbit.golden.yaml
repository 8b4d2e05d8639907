# Golden test of graphs/shot-orbit.yaml at frame 12 of its shot (strata test; references in
# shot-orbit/ beside this file, written by scripts/update-goldens.sh): its stack (the preview's
# estimators with MIS for the light, denoised by the shot's own filters) at 64x64, each estimate
# one frame without reuse along the shot. The perturbations look at the layers before their
# filters.
strata_test: 1
graph: ../../graphs/shot-orbit.yaml
shot_frame: 12     # mid-move, mid-fade: the tracks applied as strata render --shot does
size: 64x64
estimates: 128       # M: the reference's estimates (seeds 1000 and up)
test_estimates: 24   # R: estimates a run averages (seeds 7 and up)
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:   # strata test --perturb: each must turn its layers red
  - {name: kd -3%, set: ["layers.kd=[0.8245, 0.9]"], fails: [diffuse], quick: true}
  - {name: ks -3%, set: ["layers.ks=[0.1455, 0.1]"], fails: [specular], quick: true}
  - {name: rotate +5deg, set: ["sky.rotate=-85"], fails: [diffuse, specular], quick: true}
  - {name: kt +10%, set: ["layers.kt=[0.88, 0.5]"], fails: [scatter], quick: true}
