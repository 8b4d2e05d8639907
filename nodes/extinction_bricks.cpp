#include "extinction_bricks.h"

#include <algorithm>
#include <cmath>

#include "shader_bindings.h"

namespace strata::nodes {

std::vector<float> maxExtinctionPerBrick(const std::vector<float>& brickMinMax,
                                         const std::vector<float>& lut, float sigmaScale) {
  const int n = int(lut.size() / 4);
  // The entries a linearly filtered read at value s mixes: floor(s·n − ½) and the next one;
  // the brick's range is widened by the margin the shaders allow for filtering (1/1024).
  auto entry = [n](double s) { return std::clamp(int(std::floor(s * n - 0.5)), 0, n - 1); };
  std::vector<float> out(brickMinMax.size() / 4);
  for (size_t b = 0; b < out.size(); ++b) {
    const int i0 = entry(brickMinMax[4 * b] - 1.0 / 1024);
    const int i1 = std::min(n - 1, entry(brickMinMax[4 * b + 1] + 1.0 / 1024) + 1);
    float a = 0;
    for (int i = i0; i <= i1; ++i) a = std::max(a, lut[4 * size_t(i) + 3]);
    a = std::clamp(a, 0.0f, 0.999999f);  // as common/transfer.glsl clamps
    out[b] = a > 0 ? float(-std::log(1.0 - a) * sigmaScale) : 0.0f;
  }
  return out;
}

const gl::Texture& ExtinctionBricks::get(const std::shared_ptr<const VolumeResource>& volume,
                                         const std::shared_ptr<const TransferResource>& transfer,
                                         GpuServices& gpu) {
  if (grid_ && volume_.lock() == volume && transfer_.lock() == transfer) return *grid_;
  const glm::ivec3 n = volume->brickDims;
  const std::vector<float> grid = maxExtinctionPerBrick(
      volume->bricks->readRgba(), transfer->lut->readRgba(), sigmaScale(*volume, *transfer));
  grid_ = std::make_unique<gl::Texture>(gl::Texture::create3D(GL_R32F, n.x, n.y, n.z));
  grid_->setFilter(GL_NEAREST, GL_CLAMP_TO_EDGE);
  gpu.countTexture();
  glTextureSubImage3D(grid_->id(), 0, 0, 0, 0, n.x, n.y, n.z, GL_RED, GL_FLOAT, grid.data());
  volume_ = volume;
  transfer_ = transfer;
  ++builds_;
  return *grid_;
}

void ExtinctionBricks::bind(GLuint p, const VolumeResource& v) const {
  glBindTextureUnit(kUnitBricks, v.bricks->id());
  gl::setUniform(p, "uBricks", kUnitBricks);
  glBindTextureUnit(kUnitBrickExtinction, grid_->id());
  gl::setUniform(p, "uBrickExtinction", kUnitBrickExtinction);
  glProgramUniform3i(p, glGetUniformLocation(p, "uBrickDims"), v.brickDims.x, v.brickDims.y,
                     v.brickDims.z);
}

}  // namespace strata::nodes
