#pragma once
// Empty-space skipping for marches that accumulate attenuation (Scatter, Transmission, the light
// cache): per brick of the volume's min–max grid (VolumeResource::bricks), the largest
// extinction the transfer function gives any value a trilinear sample inside the brick can
// take. A brick whose largest extinction is 0 attenuates nothing (common/scatter_march.glsl).
// Depends on the volume and the transfer function only: a pass keeps it across camera moves,
// gains and passes, and rebuilds it when either is another resource.
#include <memory>
#include <vector>

#include "exec/gpu_services.h"
#include "exec/resources.h"

namespace strata::nodes {

constexpr int kUnitBrickExtinction = 3;  // a pass-specific unit (shader_bindings.h)

// The grid on the CPU: `brickMinMax` as VolumeResource::bricks reads back (RGBA per brick, R
// the minimum, G the maximum), `lut` as TransferResource::lut does (RGBA per entry, A the
// opacity per reference step, sampled with linear filtering), extinction σ = −ln(1 − a)·scale.
std::vector<float> maxExtinctionPerBrick(const std::vector<float>& brickMinMax,
                                         const std::vector<float>& lut, float sigmaScale);

class ExtinctionBricks {
 public:
  // The grid (R32F, the volume's brick dims) for this volume and transfer function.
  const gl::Texture& get(const std::shared_ptr<const VolumeResource>& volume,
                         const std::shared_ptr<const TransferResource>& transfer, GpuServices& gpu);
  // Binds it with the volume's min–max bricks for common/scatter_march.glsl's skipping.
  void bind(GLuint program, const VolumeResource& volume) const;
  int builds() const { return builds_; }

 private:
  std::weak_ptr<const VolumeResource> volume_;
  std::weak_ptr<const TransferResource> transfer_;
  std::unique_ptr<gl::Texture> grid_;
  int builds_ = 0;
};

// The extinction scale the shaders use (common/transfer.glsl's uSigmaScale).
inline float sigmaScale(const VolumeResource& v, const TransferResource& tf) {
  return 1.0f / (tf.referenceStepVoxels * v.minVoxelWorld());
}

}  // namespace strata::nodes
