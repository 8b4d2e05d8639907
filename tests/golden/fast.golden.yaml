# Golden test of graphs/fast.yaml (strata test; its references are fast/ beside this file, written
# by scripts/update-goldens.sh). The preview's counts with FastScatter: the same estimates as the
# preview's test.
strata_test: 1
graph: ../../graphs/fast.yaml
size: 64x64
estimates: 256       # M: the reference's estimates, seeds from reference_seed
test_estimates: 64   # R: estimates a run averages, seeds from seed
passes: 1
seed: 7
reference_seed: 100000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["layers.kd=[0.8245, 0.9]"], fails: [diffuse]}
  - {name: ks -3%, set: ["layers.ks=[0.1455, 0.1]"], fails: [specular]}
  - {name: rotate +5deg, set: ["sky.rotate=-85"], fails: [diffuse, specular]}
  - {name: AO reach +10%, set: ["ao.step_length=4.4"], fails: [ao]}
  - {name: kt +10%, set: ["layers.kt=[0.88, 0.5]"], fails: [scatter]}
  - {name: second kd +10%, set: ["layers.kd=[0.85, 0.99]"], fails: [scatter]}
  - {name: opacity +10%, set: ["tf.opacity=[[0, 0], [0.12, 0], [0.2, 0.044], [0.45, 0.088], [1, 0.165]]"], fails: [scatter]}
