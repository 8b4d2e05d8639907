// Attenuation between isosurfaces from the transfer function. An opacity a per reference step
// Δref is the extinction σ = −ln(1 − a)/Δref, so any step Δ attenuates by (1 − a)^(Δ/Δref):
// the usual opacity correction, kept in optical depth so that products never underflow.
uniform sampler1D uTransfer;
uniform float uSigmaScale;  // 1 / (reference step in world units)

float extinction(float s) {
  float a = clamp(textureLod(uTransfer, s, 0.0).a, 0.0, 0.999999);
  return -log(1.0 - a) * uSigmaScale;
}

const float kOpaqueDepth = 30.0;  // exp(−30) ≈ 1e−13: nothing useful gets through
