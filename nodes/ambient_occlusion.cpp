// AmbientOcclusion: the fraction of hemisphere rays from each hit that never meet a surface.
#include "cut_bindings.h"
#include "decl_helpers.h"
#include "exec/accumulator.h"
#include "exec/chunked_work.h"
#include "exec/node_impl.h"
#include "nodes.h"
#include "sample_counter.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

class AmbientOcclusionNode : public NodeImpl {
  std::shared_ptr<gl::Texture> frame_, frameVariance_;
  Accumulator acc_;
  SampleCounter counter_;
  ChunkedWork work_{1};  // slot 0: open rays so far

 public:
  void execute(ExecContext& ctx) override {
    auto hit = ctx.required<HitResource>("hit");
    const ParamView& p = ctx.params();
    const int w = hit->camera->width, h = hit->camera->height;
    const bool skip = p.flag("skip_empty");
    gl::Defines defines{{"NUM_SURFACES", std::to_string(hit->surfaces->count())},
                        {"SKIP_EMPTY", skip ? "1" : "0"},
                        {"BRICK_SIZE", std::to_string(VolumeResource::kBrickSize)},
                        {"WORK_SLOTS", "1"}};
    for (auto& d : randomDefines(p.text("random"))) defines.push_back(d);
    for (auto& d : cutDefines(*hit->volume, cut::View::Light)) defines.push_back(d);
    auto program = ctx.gpu().shaders().compute("ambient_occlusion.comp", defines, ctx.id());
    const GLuint prog = program->id();
    const float voxel = hit->volume->minVoxelWorld();
    bindVolume(prog, *hit->volume);
    bindCut(prog, *hit->volume, cut::View::Light);
    bindRandom(prog, ctx.gpu(), ctx.run().seed, int(ctx.sampleIndex()));
    gl::setUniform(prog, "uRays", int(p.integer("rays")));
    gl::setUniform(prog, "uSteps", int(p.integer("steps")));
    gl::setUniform(prog, "uStepLength", float(p.number("step_length")) * voxel);
    gl::setUniform(prog, "uOffset", float(p.number("offset")) * voxel);
    bindHit(prog, *hit);
    if (skip) {
      glBindTextureUnit(kUnitBricks, hit->volume->bricks->id());
      gl::setUniform(prog, "uBricks", kUnitBricks);
      const glm::ivec3 b = hit->volume->brickDims;
      glProgramUniform3i(prog, glGetUniformLocation(prog, "uBrickDims"), b.x, b.y, b.z);
    }
    frame_ = ctx.gpu().image(w, h, std::move(frame_));
    frameVariance_ = ctx.gpu().image(w, h, std::move(frameVariance_));
    bindStorage(0, *frame_);
    bindStorage(1, *frameVariance_);
    // A ray: `steps` steps, each a crossing test per surface (and, skipping, a brick test).
    const int64_t surfaces = hit->surfaces->count();
    const int64_t steps = p.integer("steps");
    // A physical cut: per step and surface two or three distances.
    const int64_t cutPasses = 3 * cutLoopPasses(*hit->volume, cut::View::Light);
    WorkShape shape{w,
                    h,
                    p.integer("rays"),
                    1 + steps * (1 + surfaces * ((skip ? 2 : 1) + cutPasses)),
                    16,
                    "a ray of " + std::to_string(steps) + " steps"};
    work_.run(ctx, prog, shape, [&] { counter_.reset(); });
    const int64_t rays = std::max<int64_t>(1, counter_.read(1));  // from hit pixels only
    ctx.reportSamples("volume_samples_per_ray", (int64_t(counter_.read(0)) + rays / 2) / rays);
    auto out = std::make_shared<ImageResource>();
    out->type = PortType::Scalar;
    const Estimate e =
        acc_.add(ctx.gpu(), *frame_, frameVariance_.get(), ctx.history("ao"), hit, ctx.id());
    out->texture = e.mean;
    out->variance = e.variance;
    out->hit = hit;
    ctx.setOutput("ao", out);
    ctx.reportSamples("passes", acc_.frames());
    ctx.reportSamples("rays", p.integer("rays") * acc_.frames());
  }
};

}  // namespace

NodeDecl ambientOcclusionDecl() {
  NodeDecl d;
  d.type = "AmbientOcclusion";
  d.category = NodeCategory::Pass;
  d.stochastic = true;
  d.sampleParams = {"rays"};
  d.doc =
      "Fraction of hemisphere rays from each hit that never meet a surface of the set again "
      "within steps × step_length (paper, section 6). Composite multiplies it in.";
  d.params = {
      intParam("rays", 32, "rays per pixel over the hemisphere", 1, 1 << 16),
      intParam("steps", 10, "steps per ray", 1, 4096),
      floatParam("step_length", 4.0, "length of one step, in voxels (long steps: the paper's)",
                 1e-3, 1e4),
      floatParam("offset", 1.0, "start this many voxels off the surface, along the normal", 0, 100),
      randomParam(),
      // Occlusion does not depend on the view: by default a move keeps all of it. A shot that
      // denoises AO may keep none (each reprojection's bilinear read blurs it a little).
      intParam("view_history", 1 << 20,
               "passes of the estimate kept across a camera move (the editor's, a shot's next "
               "frame with reuse): by default all of them; 0 starts it over",
               0, 1 << 20),
      boolParam("skip_empty", false,
                "jump over bricks of 8³ voxels that hold no isovalue: same result, fewer samples, "
                "but AO's rays point every way, and on a SIMD CPU rasterizer the divergence "
                "costs more than the samples saved (measured 2x slower on llvmpipe)"),
  };
  d.inputs = {inputPort("hit", {PortType::Hit}, "FirstHit's G-buffer")};
  // Occlusion at a surface point does not depend on where it is seen from: its history is
  // bounded only by `view_history` (all of it by default).
  d.outputs = {{"ao", PortType::Scalar, "unoccluded fraction, 0..1", ViewReuse::Bounded}};
  d.historyParam = "view_history";
  d.create = [] { return std::make_unique<AmbientOcclusionNode>(); };
  return d;
}

}  // namespace strata::nodes
