#include "scatter_common.h"

#include <algorithm>
#include <cmath>

#include "cut_bindings.h"
#include "cut_links.h"
#include "decl_helpers.h"
#include "exec/accumulator.h"
#include "exec/chunked_work.h"
#include "exec/node_impl.h"
#include "extinction_bricks.h"
#include "graph/diagnostics.h"
#include "graph/param_view.h"
#include "light_cache.h"
#include "paper_lobe.h"
#include "sample_counter.h"
#include "sampling/paper_sampling.h"
#include "shader_bindings.h"
#include "spherical_harmonics.h"

namespace strata::nodes {

namespace {

class ScatterNode : public NodeImpl {
 public:
  explicit ScatterNode(ScatterMode mode) : mode_(mode) {}

  void execute(ExecContext& ctx) override {
    auto hit = ctx.required<HitResource>("hit");
    auto env = ctx.required<EnvironmentResource>("environment");
    auto tf = ctx.required<TransferResource>("transfer");
    auto cache = ctx.input<LightCacheResource>("light_cache");
    const SurfacesResource& s = *hit->surfaces;
    const ParamView& p = ctx.params();
    const int from = int(p.integer("from"));
    const int to = mode_ == ScatterMode::Transmission ? from : int(p.integer("to"));
    if (from >= s.count() || to >= s.count())
      ctx.fail("needs surface " + std::to_string(std::max(from, to)) + " but the surface set has " +
               std::to_string(s.count()));
    if (cache &&
        (cache->volume != hit->volume || cache->transfer != tf || cache->environment != env))
      ctx.fail(
          "its light cache was built from another volume, transfer function or environment "
          "than the pass reads");
    const int w = hit->camera->width, h = hit->camera->height;
    const bool refraction = s.ior[from] != 1.0f;
    const std::string sampler = mode_ == ScatterMode::Fast ? "paper" : p.text("sampler");
    const int estimator = sampler == "mis" ? 2 : sampler == "importance" ? 1 : 0;
    const bool phong = p.text("lobe") == "phong";
    const bool irradiance =
        mode_ == ScatterMode::Fast && !cache && p.text("way_out") == "irradiance";
    const bool skip = p.flag("skip_empty");

    // The first four defines keep their order: tests look for that prefix of the shader key.
    gl::Defines defines{{"NUM_SURFACES", std::to_string(s.count())},
                        {"MODE", std::to_string(int(mode_))},
                        {"REFRACTION", refraction ? "1" : "0"}};
    for (auto& d : environmentDefines(*env)) defines.push_back(d);
    for (auto& d : cutDefines(*hit->volume, cut::View::Light)) defines.push_back(d);
    for (auto& d : randomDefines(p.text("random"))) defines.push_back(d);
    defines.push_back({"LOBE", phong ? "1" : "0"});
    defines.push_back({"SAMPLER", std::to_string(estimator)});
    defines.push_back({"LIGHT_CACHE", cache ? "1" : "0"});
    defines.push_back({"WAY_OUT", irradiance ? "1" : "0"});
    defines.push_back({"SKIP_EMPTY", skip ? "1" : "0"});
    defines.push_back({"BRICK_SIZE", std::to_string(VolumeResource::kBrickSize)});
    defines.push_back({"WORK_SLOTS", "2"});
    auto program = ctx.gpu().shaders().compute("scatter.comp", defines, ctx.id());
    const GLuint prog = program->id();

    std::vector<float> alphaT, albedo;
    for (int k = 0; k < s.count(); ++k) {
      alphaT.push_back(float(sampling::focusWeight(s.q[k], s.threshold)));
      albedo.insert(albedo.end(), {s.color[k].x, s.color[k].y, s.color[k].z});
    }
    const float voxel = hit->volume->minVoxelWorld();
    bindVolume(prog, *hit->volume);
    bindCut(prog, *hit->volume, cut::View::Light);
    bindEnvironment(prog, *env);
    if (estimator == 2) {
      bindEnvironmentSampling(prog, *env);
      std::vector<float> z;
      for (int k = 0; k < s.count(); ++k)
        z.push_back(float(focusedLobeNormalization(s.q[k], alphaT[k])));
      gl::setUniformArray(prog, "uLobeNorm", z);
    }
    bindRandom(prog, ctx.gpu(), ctx.run().seed, int(ctx.sampleIndex()));
    glBindTextureUnit(kUnitTransfer, tf->lut->id());
    gl::setUniform(prog, "uTransfer", kUnitTransfer);
    gl::setUniform(prog, "uSigmaScale", sigmaScale(*hit->volume, *tf));
    if (skip) {
      bricks_.get(hit->volume, tf, ctx.gpu());
      bricks_.bind(prog, *hit->volume);
    }
    if (cache) bindLightCache(prog, *cache);
    if (irradiance) {
      const sh::Coeffs& c = envHarmonics_.get(env, ctx.gpu());
      std::vector<float> flat;
      for (const auto& k : c) flat.insert(flat.end(), {float(k.x), float(k.y), float(k.z), 0.0f});
      glProgramUniform4fv(prog, glGetUniformLocation(prog, "uEnvSh"), sh::kCoeffs, flat.data());
    }
    const glm::vec3 eye = hit->camera->position;
    gl::setUniform(prog, "uEye", eye.x, eye.y, eye.z);
    gl::setUniformArray(prog, "uKt", s.kt);
    gl::setUniformArray(prog, "uQ", s.q);
    gl::setUniformArray(prog, "uAlphaT", alphaT);
    gl::setUniformArray(prog, "uIor", s.ior);
    gl::setUniformArray(prog, "uKd", s.kd);
    gl::setUniformArray3(prog, "uAlbedo", albedo);
    gl::setUniform(prog, "uFrom", from);
    gl::setUniform(prog, "uTo", to);
    const int primary = int(p.integer("primary"));
    const int secondary = mode_ == ScatterMode::Full ? int(p.integer("secondary")) : 1;
    gl::setUniform(prog, "uPrimary", primary);
    gl::setUniform(prog, "uSecondary", secondary);
    gl::setUniform(prog, "uStep", float(p.number("step")) * voxel);
    gl::setUniform(prog, "uRefine", 8);
    gl::setUniform(prog, "uMissEnvironment",
                   mode_ == ScatterMode::Transmission || p.text("miss") == "environment" ? 1 : 0);
    bindHit(prog, *hit);

    frameOut_ = ctx.gpu().image(w, h, std::move(frameOut_));
    frameAtt_ = ctx.gpu().image(w, h, std::move(frameAtt_));
    bindStorage(0, *frameOut_);
    bindStorage(1, *frameAtt_);
    work_.run(ctx, prog,
              workShape(*hit, p, primary, secondary, cache != nullptr, irradiance, estimator == 2),
              [&] { counter_.reset(); });
    // The layer goes out as an estimate: its variance from the spread between frames (from the
    // fourth on; unknown before, where a Denoise estimates it from the neighbourhood), and the
    // hit it was computed on. The pass measures no variance among its own samples yet. Across
    // a camera move (the editor's orbit, a shot's next frame) it keeps at most `view_history`
    // passes, reprojected: the lobe about the refracted view follows the eye, as specular does.
    const History history = ctx.history(outputName());
    const bool reset = history.kind != History::Kind::Continue;
    const Estimate e = accOut_.add(ctx.gpu(), *frameOut_, nullptr, history, hit, ctx.id());
    auto out = std::make_shared<ImageResource>();
    out->texture = e.mean;
    out->variance = e.variance;
    out->hit = hit;
    auto att = std::make_shared<ImageResource>();
    att->type = PortType::Scalar;
    att->texture = accAtt_.add(ctx.gpu(), *frameAtt_, reset, ctx.id());
    ctx.setOutput(outputName(), out);
    ctx.setOutput("attenuation", att);
    reportSettings(ctx, p, primary, secondary, cache != nullptr, irradiance, skip);
  }

 private:
  // The frame's index space (scatter.comp): Scatter's (primary, secondary) pairs, then its
  // environment directions for the rays that miss `to`; the other passes' primaries. Loop
  // passes are bounded by the longest march through the box at this step.
  WorkShape workShape(const HitResource& hit, const ParamView& p, int primary, int secondary,
                      bool cache, bool irradiance, bool mis) const {
    // A physical cut costs its distances at every step.
    const int64_t march = hit.volume->marchSteps(p.number("step")) *
                          (1 + cutPassesPerSample(*hit.volume, cut::View::Light));
    const int64_t firstLeg = march + 8 + 2;  // the march to `to`, its refinement, the gradient
    const int64_t harmonics = cache || irradiance ? 40 : 0;
    WorkShape s;
    s.width = hit.camera->width;
    s.height = hit.camera->height;
    s.passesPerChunk = 32;
    if (mode_ == ScatterMode::Transmission) {
      s.samples = cache ? 1 : primary;
      s.passesPerSample = cache ? harmonics : march + 1;
      s.sampleText = "a ray through the volume (up to " + std::to_string(march) + " steps)";
      return s;
    }
    const bool traced = mode_ == ScatterMode::Full && !cache;
    const int perPrimary = traced ? secondary : 1;
    const bool missShare = mode_ == ScatterMode::Full && mis && p.text("miss") == "environment";
    s.samples = int64_t(primary) * perPrimary + (missShare ? std::max(1, primary / 2) : 0);
    if (traced) {
      // A pair traces one way out; a chunk that starts inside a primary retraces its first leg.
      s.passesPerSample =
          std::max(march + 1 + (firstLeg + perPrimary - 1) / perPrimary, firstLeg + 1);
      s.passesPerChunk += firstLeg;
      s.alignment = perPrimary;
      s.sampleText =
          "a (primary, secondary) pair (two marches of up to " + std::to_string(march) + " steps)";
    } else {
      s.passesPerSample = firstLeg + 1 + harmonics;
      s.sampleText = "a primary ray (a march of up to " + std::to_string(march) + " steps)";
    }
    return s;
  }

  // Sample counts, and every setting that decides what the layer converges to, for the EXR's
  // strata:samples header: "sss.sampler.mis=1 sss.light_cache=1 ...".
  void reportSettings(ExecContext& ctx, const ParamView& p, int primary, int secondary, bool cache,
                      bool irradiance, bool skip) {
    const int64_t frames = accOut_.frames();
    ctx.reportSamples("passes", frames);
    ctx.reportSamples("primary", primary * frames);
    // Transmission with a cache traces nothing at all; Scatter with one, no secondary rays.
    if (mode_ == ScatterMode::Full && !cache) ctx.reportSamples("secondary", secondary);
    ctx.reportSamples("lobe." + p.text("lobe"), 1);
    if (mode_ != ScatterMode::Fast) ctx.reportSamples("sampler." + p.text("sampler"), 1);
    ctx.reportSamples("random." + p.text("random"), 1);
    ctx.reportSamples("light_cache", cache ? 1 : 0);
    if (mode_ == ScatterMode::Fast)
      ctx.reportSamples("way_out." + std::string(irradiance ? "irradiance" : "mirrored"), 1);
    ctx.reportSamples("skip_empty", skip ? 1 : 0);
    const int64_t rays = std::max<int64_t>(1, counter_.read(1));
    ctx.reportSamples("volume_samples_per_ray", (int64_t(counter_.read(0)) + rays / 2) / rays);
  }

  std::string outputName() const {
    return mode_ == ScatterMode::Transmission ? "transmission" : "scatter";
  }
  ScatterMode mode_;
  std::shared_ptr<gl::Texture> frameOut_, frameAtt_;
  Accumulator accOut_, accAtt_;
  ExtinctionBricks bricks_;
  sh::EnvironmentHarmonics envHarmonics_;
  SampleCounter counter_;
  ChunkedWork work_{2};  // slots: (layer, lobe weight), (miss share, attenuation)
};

void check(ScatterMode mode, const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  if (mode != ScatterMode::Transmission && p.integer("to") == p.integer("from"))
    diags.error(n.loc, n.id,
                "'to' must name another surface than 'from' (the layer lies between two)");
}

// The surface set this pass reads, through hit → FirstHit → surfaces.
void checkSurfaceCount(ScatterMode mode, const NodeSpec& n, const ParamView& p,
                       const NodeDecl::Upstream& upstream, Diagnostics& diags) {
  const NodeSpec* hit = upstream(n, "hit");
  const NodeSpec* surfaces = hit ? upstream(*hit, "surfaces") : nullptr;
  if (!surfaces) return;
  const ParamSpec* iso = surfaces->param("iso");
  if (!iso) return;
  const size_t count = std::holds_alternative<std::vector<double>>(iso->value)
                           ? std::get<std::vector<double>>(iso->value).size()
                           : 1;
  const int64_t need =
      std::max(p.integer("from"), mode == ScatterMode::Transmission ? 0 : p.integer("to")) + 1;
  if (need > int64_t(count))
    diags.error(
        n.loc, n.id,
        "needs " + std::to_string(need) + " surfaces (from: " + std::to_string(p.integer("from")) +
            (mode == ScatterMode::Transmission ? "" : ", to: " + std::to_string(p.integer("to"))) +
            "), but '" + surfaces->id + "' has " + std::to_string(count) +
            ": add an isovalue, or lower 'to'");
}

// A light cache holds the light of one volume, transfer function and environment: the pass
// must read the same three nodes, or its way out would be another scene's.
void checkLightCache(const NodeSpec& n, const NodeDecl::Upstream& upstream, Diagnostics& diags) {
  const NodeSpec* cache = upstream(n, "light_cache");
  if (!cache) return;
  const NodeSpec* hit = upstream(n, "hit");
  const struct {
    const char* what;
    const NodeSpec* pass;
    const NodeSpec* cached;
    const char* via;
  } pairs[] = {
      {"volume", hit ? upstream(*hit, "volume") : nullptr, upstream(*cache, "volume"), "hit"},
      {"transfer function", upstream(n, "transfer"), upstream(*cache, "transfer"), "transfer"},
      {"environment", upstream(n, "environment"), upstream(*cache, "environment"), "environment"},
  };
  for (const auto& c : pairs)
    if (c.pass && c.cached && c.pass != c.cached)
      diags.error(n.loc, n.id,
                  "light cache '" + cache->id + "' was built from " + c.what + " '" + c.cached->id +
                      "', but this pass reads " + c.what + " '" + c.pass->id + "' (through '" +
                      c.via + "'): link the cache to the same " + c.what);
}

}  // namespace

NodeDecl scatterFamilyDecl(ScatterMode mode) {
  NodeDecl d;
  d.category = NodeCategory::Pass;
  d.stochastic = true;
  d.sampleParams = {"primary"};
  d.params = {
      intParam("primary", 4, "transmitted rays per pixel (lobe samples)", 1, 1 << 16),
      intParam("from", 0,
               "the surface the layer starts on (pixels whose first hit is another show 0)", 0, 7),
      floatParam("step", 1.0, "march step, in voxels", 1e-3, 64),
      randomParam(),
      viewHistoryParam(),
  };
  d.params.push_back(enumParam(
      "lobe", "paper", {"paper", "phong"},
      "the transmission lobe, and so what the layer converges to. paper: the sign fold and "
      "focusing of eqs. 6–10, self-normalized (its lobe is the weight times the focusing "
      "density, narrower than (t·d)^q); phong: the normalized Phong lobe (q+1)/2π (t·d)^q, "
      "sampled exactly with its density (unbiased, no threshold)"));
  if (mode == ScatterMode::Full)
    d.params.push_back(enumParam(
        "sampler", "paper", {"paper", "importance", "mis"},
        "the way out from the second surface (unbiased each, the same target): paper: uniform "
        "hemisphere directions (eq. 6 fold); importance: cosine-weighted; mis: half cosine, "
        "half the environment by its luminance, balance heuristic; and the rays that miss 'to' "
        "and see the sky straight through by MIS with max(1, primary/2) environment "
        "directions"));
  if (mode == ScatterMode::Transmission)
    d.params.push_back(enumParam(
        "sampler", "paper", {"paper", "mis"},
        "the read of the environment behind: paper: the lobe's own directions; mis: half the "
        "rays from the lobe, half from the environment by its luminance, balance heuristic"));
  d.params.push_back(boolParam(
      "skip_empty", false,
      "jump over bricks of 8³ voxels with no extinction (and, marching to 'to', no crossing of "
      "it): same result bit for bit, fewer samples; off by default: on llvmpipe the divergent "
      "rays make it slower (docs/performance.md)"));
  if (mode != ScatterMode::Transmission) {
    d.params.push_back(intParam("to", 1, "the surface the transmitted ray scatters on", 0, 7));
    d.params.push_back(enumParam("miss", "environment", {"environment", "none"},
                                 "a ray that never meets 'to': the environment seen through the "
                                 "attenuation, or nothing"));
  }
  if (mode == ScatterMode::Fast)
    d.params.push_back(enumParam(
        "way_out", "mirrored", {"mirrored", "irradiance"},
        "mirrored: the paper's one lookup of the environment in the mirrored direction; "
        "irradiance: the environment's irradiance about the second surface's normal (order-2 "
        "spherical harmonics, projected once per environment): noise-free, and the diffuse "
        "reflection the traced way out estimates"));
  if (mode == ScatterMode::Full)
    d.params.insert(
        d.params.begin() + 1,
        intParam("secondary", 4, "rays per primary from the second surface", 1, 1 << 16));
  if (mode == ScatterMode::Full) d.sampleParams.push_back("secondary");
  d.inputs = {
      inputPort("hit", {PortType::Hit}, "FirstHit's G-buffer"),
      inputPort("environment", {PortType::Environment}, "the light"),
      inputPort("transfer", {PortType::Transfer}, "attenuation between the surfaces"),
      inputPort("light_cache", {PortType::LightCache},
                mode == ScatterMode::Transmission
                    ? "optional: read the light behind from this cache (the lobe-convolved "
                      "harmonics at the first hit) instead of tracing it: no rays, no noise, "
                      "and the cache's blur"
                    : "optional: read the way out from this cache (its irradiance about the "
                      "second surface's normal) instead of tracing it",
                false),
  };
  const std::string out = mode == ScatterMode::Transmission ? "transmission" : "scatter";
  // The attenuation starts over on a move: it is read at the first hit, which moved.
  d.outputs = {{out, PortType::Color, "the layer", ViewReuse::Bounded},
               {"attenuation", PortType::Scalar, "mean transmittance of the first leg"}};
  d.historyParam = "view_history";
  d.check = [mode](const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
    check(mode, n, p, diags);
  };
  d.checkLinks = [mode](const NodeSpec& n, const ParamView& p, const NodeDecl::Upstream& up,
                        Diagnostics& diags) {
    checkSurfaceCount(mode, n, p, up, diags);
    checkLightCache(n, up, diags);
    checkLightCacheCut(n, up, diags);
  };
  d.create = [mode] { return std::make_unique<ScatterNode>(mode); };
  return d;
}

}  // namespace strata::nodes
