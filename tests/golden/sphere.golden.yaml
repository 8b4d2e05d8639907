# Golden test of graphs/sphere.yaml (strata test; its references are sphere/ beside this file,
# written by scripts/update-goldens.sh). The analytic sphere under the gradient sky: no map, so no
# rotation check.
strata_test: 1
graph: ../../graphs/sphere.yaml
size: 64x64
estimates: 64        # M: the reference's estimates, seeds from reference_seed
test_estimates: 4    # R: estimates a run averages, seeds from seed
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["surf.kd=0.776"], fails: [diffuse]}
  - {name: ks -3%, set: ["surf.ks=0.388"], fails: [specular]}
