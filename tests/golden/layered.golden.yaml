# Golden test of graphs/layered.yaml (strata test; its references are layered/ beside this file,
# written by scripts/update-goldens.sh). Two scattering layers under the courtyard HDR (no sun:
# the trimmed mean helps little here).
strata_test: 1
graph: ../../graphs/layered.yaml
size: 64x64
estimates: 256       # M: the reference's estimates, seeds from reference_seed
test_estimates: 64   # R: estimates a run averages, seeds from seed (AO reach +10% moves its AO by ~0.12%: this reaches it)
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["layers.kd=[0.776, 0.9, 0.9]"], fails: [diffuse]}
  - {name: rotate +5deg, set: ["sky.rotate=185"], fails: [diffuse]}
  - {name: AO reach +10%, set: ["ao.step_length=4.4"], fails: [ao]}
  - {name: kt +10%, set: ["layers.kt=[0.88, 0.6, 0.6]"], fails: [grey_scatter, white_scatter]}
  - {name: grey kd +10%, set: ["layers.kd=[0.8, 0.99, 0.9]"], fails: [grey_scatter]}
  - {name: white kd +10%, set: ["layers.kd=[0.8, 0.9, 0.99]"], fails: [white_scatter]}
  - {name: opacity +10%, set: ["tf.opacity=[[0, 0], [0.12, 0], [0.2, 0.033], [0.45, 0.066], [1, 0.132]]"], fails: [grey_scatter, white_scatter]}
