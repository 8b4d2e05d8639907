#pragma once
// GL services every pass shares: shaders, image allocation, dispatch, the paper's random
// direction texture. Counters let tests prove what a graph did and did not cost.
#include <cstdint>
#include <map>
#include <memory>

#include "gl/context.h"
#include "gl/objects.h"
#include "gl/shader_library.h"

namespace strata {

struct GpuCounters {
  int64_t dispatches = 0;
  int64_t textures = 0;  // textures allocated by nodes
};

class GpuServices {
 public:
  GpuServices(std::string shaderDir, gl::ContextInfo info);

  gl::ShaderLibrary& shaders() { return shaders_; }
  const gl::ContextInfo& info() const { return info_; }
  // The driver's per-invocation loop limit, measured at start (0: none found).
  int64_t loopLimit() const { return info_.loopLimit; }
  GpuCounters& counters() { return counters_; }

  // An RGBA32F image; `reuse` is returned as is when it already has that size.
  std::shared_ptr<gl::Texture> image(int w, int h, std::shared_ptr<gl::Texture> reuse = nullptr);
  // Counts a texture a node made itself (volumes, lookup tables).
  void countTexture() { ++counters_.textures; }

  // Runs `program` over a w×h grid in 8×8 groups and makes its image writes visible. For
  // passes whose invocations loop little and a fixed number of times; marching passes go
  // through ChunkedWork (exec/chunked_work.h).
  void dispatch2D(GLuint program, int w, int h);

  // The paper's pre-computed random unit vectors (section 5): kRandomSize³ texels, RGBA32F,
  // xyz uniform on the sphere, w uniform in [0, 1). One texture per seed, made on first use;
  // at most kRandomKept are kept (4 MiB each), the least recently used going first, so a shot
  // with a seed per frame does not hold one per frame. A run draws with one seed, so the
  // texture just returned is never the one dropped before its dispatch.
  static constexpr int kRandomSize = 64;
  static constexpr size_t kRandomKept = 4;
  const gl::Texture& randomVectors(uint32_t seed);
  size_t randomTexturesKept() const { return random_.size(); }

 private:
  gl::ShaderLibrary shaders_;
  gl::ContextInfo info_;
  GpuCounters counters_;
  struct RandomTexture {
    std::unique_ptr<gl::Texture> texture;
    uint64_t lastUse = 0;
  };
  std::map<uint32_t, RandomTexture> random_;
  uint64_t randomUses_ = 0;
};

// The same vectors on the CPU, for tests and reference implementations.
std::vector<float> makeRandomVectors(uint32_t seed, int size);

}  // namespace strata
