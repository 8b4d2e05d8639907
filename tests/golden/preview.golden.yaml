# Golden test of graphs/preview.yaml (strata test; its references are preview/ beside this file,
# written by scripts/update-goldens.sh). Its diffuse layer has 8 samples under a sun: one
# estimate's layer mean spreads by 1.6%, most of it shared by all pixels (the vector texture is
# one per seed), so more passes hardly help; 24 estimates per run bring a 3% albedo error well
# inside reach.
strata_test: 1
graph: ../../graphs/preview.yaml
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
  - {name: AO reach +10%, set: ["ao.step_length=4.4"], fails: [ao], quick: true}
  - {name: kt +10%, set: ["layers.kt=[0.88, 0.5]"], fails: [scatter], quick: true}
  - {name: second kd +10%, set: ["layers.kd=[0.85, 0.99]"], fails: [scatter]}
  - {name: opacity +10%, set: ["tf.opacity=[[0, 0], [0.12, 0], [0.2, 0.044], [0.45, 0.088], [1, 0.165]]"], fails: [scatter]}
