#include "exec/gpu_services.h"

#include <cmath>
#include <vector>

#include "base/error.h"
#include "gl/loop_probe.h"
#include "io/volume_headers.h"
#include "sampling/paper_sampling.h"
#include "sampling/rng.h"

namespace strata {

GpuServices::GpuServices(std::string shaderDir, gl::ContextInfo info)
    : shaders_(std::move(shaderDir)), info_(std::move(info)) {
  // Once per context, for every way a context is made (headless, the editor's window).
  info_.loopLimit = gl::probeLoopLimit();
}

std::shared_ptr<gl::Texture> GpuServices::image(int w, int h, std::shared_ptr<gl::Texture> reuse) {
  if (reuse && reuse.use_count() == 1 && reuse->width() == w && reuse->height() == h) return reuse;
  // Before the GL is asked: llvmpipe would try to allocate anything, then fail later.
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  if (info_.max2DTextureSize > 0 && (w > info_.max2DTextureSize || h > info_.max2DTextureSize))
    throw Error("a " + size + " image is larger than the largest 2D texture this GL supports (" +
                std::to_string(info_.max2DTextureSize) + " per side)");
  io::checkMemoryBudget("image", size + " RGBA32F", uint64_t(w) * uint64_t(h) * 16);
  ++counters_.textures;
  return std::make_shared<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, w, h));
}

void GpuServices::dispatch2D(GLuint program, int w, int h) {
  glUseProgram(program);
  glDispatchCompute((w + 7) / 8, (h + 7) / 8, 1);
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                  GL_TEXTURE_UPDATE_BARRIER_BIT);
  ++counters_.dispatches;
}

std::vector<float> makeRandomVectors(uint32_t seed, int size) {
  const size_t n = static_cast<size_t>(size) * size * size;
  std::vector<float> data(n * 4);
  sampling::Pcg32 rng(seed, 0x5eed);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 d = sampling::uniformSphere(rng.uniform(), rng.uniform());
    data[4 * i + 0] = static_cast<float>(d.x);
    data[4 * i + 1] = static_cast<float>(d.y);
    data[4 * i + 2] = static_cast<float>(d.z);
    data[4 * i + 3] = static_cast<float>(rng.uniform());
  }
  return data;
}

const gl::Texture& GpuServices::randomVectors(uint32_t seed) {
  if (!random_.count(seed) && random_.size() >= kRandomKept) {
    auto oldest = random_.begin();
    for (auto it = random_.begin(); it != random_.end(); ++it)
      if (it->second.lastUse < oldest->second.lastUse) oldest = it;
    random_.erase(oldest);
  }
  RandomTexture& slot = random_[seed];
  slot.lastUse = ++randomUses_;
  if (!slot.texture) {
    const std::vector<float> data = makeRandomVectors(seed, kRandomSize);
    slot.texture = std::make_unique<gl::Texture>(
        gl::Texture::create3D(GL_RGBA32F, kRandomSize, kRandomSize, kRandomSize));
    slot.texture->setFilter(GL_NEAREST, GL_REPEAT);
    glTextureSubImage3D(slot.texture->id(), 0, 0, 0, 0, kRandomSize, kRandomSize, kRandomSize,
                        GL_RGBA, GL_FLOAT, data.data());
  }
  return *slot.texture;
}

}  // namespace strata
