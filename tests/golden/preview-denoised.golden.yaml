# Golden test of graphs/preview-denoised.yaml (strata test; its references are
# preview-denoised/ beside this file, written by scripts/update-goldens.sh). Every stochastic
# layer is there twice, as it comes and through its Denoise: a denoised layer's pixels share
# most of their noise over the filter's footprint, which the layer-mean t-test allows for
# (its variance comes from the reference's own estimates, not from the pixels').
strata_test: 1
graph: ../../graphs/preview-denoised.yaml
size: 64x64
estimates: 64        # M: the reference's estimates, seeds from reference_seed
test_estimates: 8    # R: estimates a run averages, seeds from seed
passes: 1
seed: 7
reference_seed: 1000
false_alarm: 1e-4    # per graph, Bonferroni over its layer-mean tests
power: 0.9
perturbations:
  - {name: kd -3%, set: ["layers.kd=[0.8245, 0.9]"], fails: [diffuse, diffuse_dn], quick: true}
  - {name: ks -3%, set: ["layers.ks=[0.1455, 0.1]"], fails: [specular, specular_dn], quick: true}
  - {name: rotate +5deg, set: ["sky.rotate=-85"], fails: [diffuse, specular, diffuse_dn, specular_dn]}
  - {name: AO reach +10%, set: ["ao.step_length=4.4"], fails: [ao, ao_dn]}
  - {name: kt +10%, set: ["layers.kt=[0.88, 0.5]"], fails: [scatter, sss_dn], quick: true}
  - {name: second kd +10%, set: ["layers.kd=[0.85, 0.99]"], fails: [scatter, sss_dn]}
  - {name: opacity +10%, set: ["tf.opacity=[[0, 0], [0.12, 0], [0.2, 0.044], [0.45, 0.088], [1, 0.165]]"], fails: [scatter, sss_dn]}
