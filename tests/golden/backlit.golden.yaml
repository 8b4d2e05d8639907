# Golden test of graphs/backlit.yaml (strata test; its references are backlit/ beside this file,
# written by scripts/update-goldens.sh). Transmission under the sunset HDR.
strata_test: 1
graph: ../../graphs/backlit.yaml
size: 64x64
estimates: 64        # M: the reference's estimates, seeds from reference_seed
test_estimates: 16   # R: estimates a run averages, seeds from seed
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["skin.kd=0.679"], fails: [diffuse]}
  - {name: rotate +5deg, set: ["sky.rotate=5"], fails: [diffuse]}
  - {name: kt -10%, set: ["skin.kt=0.9"], fails: [transmission], quick: true}
  - {name: opacity +10%, set: ["tf.opacity=[[0, 0], [0.12, 0], [0.2, 0.022], [0.45, 0.055], [1, 0.11]]"], fails: [transmission]}
