# Golden test of graphs/head.yaml (strata test; its references are head/ beside this file, written
# by scripts/update-goldens.sh). Skin only, beauty layers.
strata_test: 1
graph: ../../graphs/head.yaml
size: 64x64
estimates: 64        # M: the reference's estimates, seeds from reference_seed
test_estimates: 8    # R: estimates a run averages, seeds from seed
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["skin.kd=0.8245"], fails: [diffuse]}
  - {name: ks -3%, set: ["skin.ks=0.1455"], fails: [specular]}
  - {name: rotate +5deg, set: ["sky.rotate=-85"], fails: [diffuse, specular]}
