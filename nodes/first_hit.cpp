// FirstHit: the G-buffer of the first isosurface every other pass reads.
#include <cmath>
#include "cut_bindings.h"
#include "cut_links.h"
#include "decl_helpers.h"

#include "exec/chunked_work.h"
#include "exec/node_impl.h"
#include "nodes.h"
#include "sample_counter.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

class FirstHitNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    auto vol = ctx.required<VolumeResource>("volume");
    auto cam = ctx.required<CameraResource>("camera");
    auto surf = ctx.required<SurfacesResource>("surfaces");
    const ParamView& p = ctx.params();

    auto hit = std::make_shared<HitResource>();
    hit->volume = vol;
    hit->camera = cam;
    hit->surfaces = surf;
    if (surf->units == SurfacesResource::Units::Raw)
      for (float iso : surf->iso)
        if (iso < vol->dataMin || iso > vol->dataMax)
          ctx.fail("isovalue " + formatValue(double(iso)) + " is outside the data range [" +
                   formatValue(vol->dataMin) + ", " + formatValue(vol->dataMax) + "] of " +
                   vol->source + " (Surfaces takes raw values unless units: normalized)");
    hit->isoNormalized = normalizedIso(*vol, *surf);
    const int w = cam->width, h = cam->height;
    // Reuse last run's textures when nobody else holds them (same size).
    hit->position = ctx.gpu().image(w, h, std::move(position_));
    hit->normal = ctx.gpu().image(w, h, std::move(normal_));
    hit->depth = ctx.gpu().image(w, h, std::move(depth_));
    hit->mask = ctx.gpu().image(w, h, std::move(mask_));
    hit->albedo = ctx.gpu().image(w, h, std::move(albedo_));
    hit->cap = ctx.gpu().image(w, h, std::move(cap_));

    const bool skip = p.flag("skip_empty");
    gl::Defines defines{{"NUM_SURFACES", std::to_string(surf->count())},
                        {"SKIP_EMPTY", skip ? "1" : "0"},
                        {"BRICK_SIZE", std::to_string(VolumeResource::kBrickSize)}};
    for (auto& d : cutDefines(*vol, cut::View::Camera)) defines.push_back(d);
    auto program = ctx.gpu().shaders().compute("first_hit.comp", defines, ctx.id());
    const GLuint prog = program->id();
    bindCamera(prog, *cam);
    bindVolume(prog, *vol);
    bindCut(prog, *vol, cut::View::Camera);
    if (skip) {
      glBindTextureUnit(kUnitBricks, vol->bricks->id());
      gl::setUniform(prog, "uBricks", kUnitBricks);
      glProgramUniform3i(prog, glGetUniformLocation(prog, "uBrickDims"), vol->brickDims.x,
                         vol->brickDims.y, vol->brickDims.z);
    }
    gl::setUniformArray(prog, "uIso", hit->isoNormalized);
    gl::setUniform(prog, "uStep", float(p.number("step")) * vol->minVoxelWorld());
    gl::setUniform(prog, "uRefine", int(p.integer("refine")));
    std::vector<float> albedo;
    for (int k = 0; k < surf->count(); ++k)
      for (int c = 0; c < 3; ++c) albedo.push_back(surf->kd[k] * surf->color[k][c]);
    gl::setUniformArray3(prog, "uAlbedo", albedo);
    bindStorage(0, *hit->position);
    bindStorage(1, *hit->normal);
    bindStorage(2, *hit->depth);
    bindStorage(3, *hit->mask);
    bindStorage(4, *hit->albedo);
    bindStorage(5, *hit->cap);
    // A camera ray crosses the box once: each step a crossing test per surface (and, skipping,
    // a brick test), then its refinement.
    const int64_t steps = vol->marchSteps(p.number("step"));
    const int64_t surfaces = surf->count();
    // A cut: per step and surface two distances (the step's, the crossing's), and a cap's
    // bisection on the distance.
    const int64_t cutPasses = cutLoopPasses(*vol, cut::View::Camera);
    const int64_t perStep = 1 + surfaces * (skip ? 2 : 1) + surfaces * 3 * cutPasses;
    const int64_t refine = p.integer("refine");
    WorkShape shape{w,  h,
                    1,  steps * perStep + surfaces * refine * (1 + cutPasses),
                    16, "a camera ray (up to " + std::to_string(steps) + " steps)"};
    work_.run(ctx, prog, shape, [&] { counter_.reset(); });
    // What empty-space skipping saves, per ray: reported with the sample counts.
    const uint64_t samples = counter_.read();
    ctx.reportSamples("volume_samples_per_ray", (int64_t(samples) + w * h / 2) / (int64_t(w) * h));

    auto image = [&](const std::shared_ptr<gl::Texture>& t, PortType type) {
      auto r = std::make_shared<ImageResource>();
      r->texture = t;
      r->type = type;
      return r;
    };
    ctx.setOutput("position", image(hit->position, PortType::Position));
    ctx.setOutput("normal", image(hit->normal, PortType::Normal));
    ctx.setOutput("depth", image(hit->depth, PortType::Depth));
    ctx.setOutput("mask", image(hit->mask, PortType::Scalar));
    ctx.setOutput("albedo", image(hit->albedo, PortType::Color));
    ctx.setOutput("cap", image(hit->cap, PortType::Scalar));
    position_ = hit->position;
    normal_ = hit->normal;
    depth_ = hit->depth;
    mask_ = hit->mask;
    albedo_ = hit->albedo;
    cap_ = hit->cap;
    ctx.setOutput("hit", hit);
  }

 private:
  std::shared_ptr<gl::Texture> position_, normal_, depth_, mask_, albedo_, cap_;
  ChunkedWork work_{0};
  SampleCounter counter_;
};

}  // namespace

NodeDecl firstHitDecl() {
  NodeDecl d;
  d.type = "FirstHit";
  d.category = NodeCategory::Pass;
  d.doc =
      "Marches camera rays to the first isosurface; refines the crossing; writes position, "
      "depth, normal (central differences) and a hit mask.";
  d.params = {
      floatParam("step", 0.5, "march step, in voxels (of the finest axis)", 1e-3, 64),
      intParam("refine", 8, "bisection steps on the crossing (then one secant step)", 0, 40),
      boolParam("skip_empty", true,
                "skip bricks of 8³ voxels that hold no isovalue (same result, fewer samples)"),
  };
  d.inputs = {
      inputPort("volume", {PortType::Volume}, "the scalar field"),
      inputPort("camera", {PortType::Camera}, "the view"),
      inputPort("surfaces", {PortType::Surfaces}, "the isosurfaces to find"),
  };
  d.outputs = {
      {"hit", PortType::Hit, "the G-buffer bundle other passes read"},
      {"position", PortType::Position, "world position of the hit"},
      {"normal", PortType::Normal, "unit normal facing the camera"},
      {"depth", PortType::Depth, "camera-space Z (1e10 where nothing was hit)"},
      {"mask", PortType::Scalar, "1 on hits, 0 elsewhere"},
      {"albedo", PortType::Color,
       "diffuse albedo k_d · colour of the surface hit (what a Denoise divides out and "
       "multiplies back); 0 elsewhere"},
      {"cap", PortType::Scalar,
       "1 where the hit is a cut's capped face (a Cutaway upstream), 0 elsewhere: the mask "
       "that isolates the cut faces in compositing"},
  };
  d.checkLinks = [](const NodeSpec& n, const ParamView&, const NodeDecl::Upstream& up,
                    Diagnostics& diags) { checkFirstHitCuts(n, up, diags); };
  d.create = [] { return std::make_unique<FirstHitNode>(); };
  return d;
}

}  // namespace strata::nodes
