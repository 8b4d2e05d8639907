// LightCache: the light arriving through the volume at each point of a coarse grid, as order-2
// spherical harmonics (nodes/light_cache.h); the scattering layers read their way out from it.
#include "light_cache.h"

#include <algorithm>
#include <cmath>

#include "cut_bindings.h"
#include "decl_helpers.h"
#include "exec/chunked_work.h"
#include "exec/node_impl.h"
#include "extinction_bricks.h"
#include "nodes.h"
#include "sample_counter.h"
#include "shader_bindings.h"

namespace strata::nodes {

glm::ivec3 lightCacheDims(const VolumeResource& v, int resolution) {
  const glm::vec3 extent = v.boxMax - v.boxMin;
  const float longest = std::max(extent.x, std::max(extent.y, extent.z));
  glm::ivec3 d;
  for (int a = 0; a < 3; ++a)
    d[a] = std::max(2, int(std::lround((resolution - 1) * extent[a] / longest)) + 1);
  return d;
}

void bindLightCache(GLuint p, const LightCacheResource& c) {
  glBindTextureUnit(kUnitLightCache, c.coefficients->id());
  gl::setUniform(p, "uLightCache", kUnitLightCache);
  glProgramUniform3i(p, glGetUniformLocation(p, "uCacheDims"), c.dims.x, c.dims.y, c.dims.z);
}

namespace {

constexpr int kShCoeffs = 9;

class LightCacheNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    auto vol = ctx.required<VolumeResource>("volume");
    auto tf = ctx.required<TransferResource>("transfer");
    auto env = ctx.required<EnvironmentResource>("environment");
    const ParamView& p = ctx.params();
    const int resolution = int(p.integer("resolution"));
    const int directions = int(p.integer("directions"));
    const bool skip = p.flag("skip_empty");
    const glm::ivec3 dims = lightCacheDims(*vol, resolution);

    gl::Defines defines{{"SKIP_EMPTY", skip ? "1" : "0"},
                        {"BRICK_SIZE", std::to_string(VolumeResource::kBrickSize)}};
    for (auto& d : environmentDefines(*env)) defines.push_back(d);
    for (auto& d : cutDefines(*vol, cut::View::Light)) defines.push_back(d);
    auto program = ctx.gpu().shaders().compute("light_cache.comp", defines, ctx.id());
    const GLuint prog = program->id();
    bindVolume(prog, *vol);
    bindCut(prog, *vol, cut::View::Light);
    bindEnvironment(prog, *env);
    bindEnvironmentSampling(prog, *env);
    glBindTextureUnit(kUnitTransfer, tf->lut->id());
    gl::setUniform(prog, "uTransfer", kUnitTransfer);
    gl::setUniform(prog, "uSigmaScale", sigmaScale(*vol, *tf));
    gl::setUniform(prog, "uStep", float(p.number("step")) * vol->minVoxelWorld());
    if (skip) {
      bricks_.get(vol, tf, ctx.gpu());
      bricks_.bind(prog, *vol);
    }
    // Half the directions follow the light where there is a map to follow; a procedural sky is
    // smooth, and the uniform set alone integrates it best.
    const bool map = env->kind == EnvironmentResource::Kind::Map;
    const int fromEnvironment = map ? directions / 2 : 0;
    gl::setUniform(prog, "uUniformDirections", directions - fromEnvironment);
    gl::setUniform(prog, "uEnvironmentDirections", fromEnvironment);
    glProgramUniform3i(prog, glGetUniformLocation(prog, "uCacheDims"), dims.x, dims.y, dims.z);

    auto cache = std::make_shared<LightCacheResource>();
    // The sums are built in place over the chunks, so a frame the editor suspends between two
    // of them must find them again: the texture is the node's, reused while nobody else holds it.
    if (!coefficients_ || coefficients_.use_count() > 1 || coefficients_->width() != dims.x ||
        coefficients_->height() != dims.y || coefficients_->depth() != dims.z * kShCoeffs) {
      coefficients_ = std::make_shared<gl::Texture>(
          gl::Texture::create3D(GL_RGBA32F, dims.x, dims.y, dims.z * kShCoeffs));
      ctx.gpu().countTexture();
    }
    cache->coefficients = coefficients_;
    glBindImageTexture(0, cache->coefficients->id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
    // Directions in chunks (exec/chunked_work.h), each adding to the sums the chunk before
    // stored in the cache itself. In one long dispatch llvmpipe returned a cache that had lost
    // part of its sums (under a gradient sky the scatter layer's mean was 0.138 at 64 and 1024
    // directions but 0.051 at 4096): its loop limiter (65535 loop passes per invocation) had
    // stopped the march loops; the chunks' check now catches any such cut.
    const int64_t march =
        vol->marchSteps(p.number("step")) * (1 + cutPassesPerSample(*vol, cut::View::Light));
    WorkShape shape{
        dims.x,     dims.y * dims.z,
        directions, march + 1 + 2 * kShCoeffs,
        32,         "a direction (a march of up to " + std::to_string(march) + " steps)"};
    work_.run(ctx, prog, shape, [&] { counter_.reset(); });
    const int64_t rays = std::max<int64_t>(1, counter_.read(1));
    ctx.reportSamples("volume_samples_per_ray", (int64_t(counter_.read(0)) + rays / 2) / rays);
    ctx.reportSamples("resolution", resolution);
    ctx.reportSamples("grid_points", int64_t(dims.x) * dims.y * dims.z);
    ctx.reportSamples("directions", directions);
    ctx.reportSamples("environment_directions", fromEnvironment);
    ctx.reportSamples("step_millivoxels", std::lround(p.number("step") * 1000));
    ctx.reportSamples("skip_empty", skip ? 1 : 0);

    cache->dims = dims;
    cache->directions = directions;
    cache->stepVoxels = float(p.number("step"));
    cache->volume = vol;
    cache->transfer = tf;
    cache->environment = env;
    ctx.setOutput("cache", cache);
  }

 private:
  ExtinctionBricks bricks_;
  SampleCounter counter_;
  ChunkedWork work_{0};  // the sums live in the cache itself
  std::shared_ptr<gl::Texture> coefficients_;
};

}  // namespace

NodeDecl lightCacheDecl() {
  NodeDecl d;
  d.type = "LightCache";
  d.category = NodeCategory::Pass;
  d.doc =
      "The environment's light arriving through the volume's attenuation at each point of a "
      "coarse grid, as order-2 spherical harmonics (radiance and transmittance), by a fixed "
      "quadrature of uniform and environment-following directions. Depends on the volume, the "
      "transfer function and the environment only: kept across camera moves, gains and passes. "
      "Scatter, FastScatter and Transmission read their way out from it (light_cache input); "
      "their progressive passes then converge to the cache's answer, not the traced one.";
  d.params = {
      intParam("resolution", 24,
               "grid points along the box's longest side (the others in "
               "proportion)",
               2, 64),
      intParam("directions", 64,
               "directions per grid point (with a map, half follow the environment's light)", 16,
               4096),
      floatParam("step", 2.0,
                 "march step to the exit, in voxels (its error is part of the "
                 "cache's, measured by scripts/bench-scatter.sh)",
                 0.25, 16),
      boolParam("skip_empty", false,
                "jump over bricks of 8³ voxels the transfer function gives no extinction (same "
                "result bit for bit, fewer samples); off by default: on llvmpipe the divergent "
                "rays make it slower (docs/performance.md)"),
  };
  d.inputs = {
      inputPort("volume", {PortType::Volume}, "the scalar field"),
      inputPort("transfer", {PortType::Transfer}, "the attenuation"),
      inputPort("environment", {PortType::Environment}, "the light"),
  };
  d.outputs = {{"cache", PortType::LightCache, "the cached light, for the scattering layers"}};
  d.create = [] { return std::make_unique<LightCacheNode>(); };
  return d;
}

}  // namespace strata::nodes
