# Golden test of graphs/cutaway.yaml (strata test; its references are cutaway/ beside this file,
# written by scripts/update-goldens.sh). The preview's stack at 64x64, with 48 estimates a run
# (at 24 a 3% albedo error sat on the threshold at this view), plus the cut's own
# perturbations: the box 5% lower must move the scattering layer (more skin gone; the cap layer's
# mean hardly moves, its ring only slides), the brain cut too the cap layer, and the light seen
# as uncut (light: camera) the AO inside the opening.
strata_test: 1
graph: ../../graphs/cutaway.yaml
size: 64x64
estimates: 128       # M: the reference's estimates (seeds 1000 and up)
test_estimates: 48   # R: estimates a run averages (seeds 7 and up)
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:   # strata test --perturb: each must turn its layers red
  - {name: kd -3%, set: ["layers.kd=[0.8245, 0.9]"], fails: [diffuse], quick: true}
  - {name: ks -3%, set: ["layers.ks=[0.1455, 0.1]"], fails: [specular], quick: true}
  - {name: kt +10%, set: ["layers.kt=[0.88, 0.5]"], fails: [scatter], quick: true}
  - {name: cut 5% lower, set: ["lid.min=[-0.1, 0.45, 0.55]"], fails: [scatter], quick: true}
  - {name: brain cut too, set: ["opened.only=[]"], fails: [cap], quick: true}
  - {name: light as if uncut, set: ["opened.light=camera"], fails: [ao], quick: true}
