# Golden test of graphs/sphere.yaml (strata test; references in sphere/ beside this file, written by
# scripts/update-goldens.sh). The analytic sphere under the gradient sky: no map, so no rotation check.
strata_test: 1
graph: ../../graphs/sphere.yaml
size: 64x64
estimates: 64          # reference: seeds 1000 and up, averaged per pixel; per-estimate layer statistics
test_estimates: 4     # a run averages this many estimates (seeds 7 and up)
frames: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4      # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["surf.kd=0.776"], fails: [diffuse]}
  - {name: ks -3%, set: ["surf.ks=0.388"], fails: [specular]}
