#include "scatter_common.h"

#include <algorithm>

#include "decl_helpers.h"
#include "exec/accumulator.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "graph/param_view.h"
#include "sampling/paper_sampling.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

class ScatterNode : public NodeImpl {
 public:
  explicit ScatterNode(ScatterMode mode) : mode_(mode) {}

  void execute(ExecContext& ctx) override {
    auto hit = ctx.required<HitResource>("hit");
    auto env = ctx.required<EnvironmentResource>("environment");
    auto tf = ctx.required<TransferResource>("transfer");
    const SurfacesResource& s = *hit->surfaces;
    const ParamView& p = ctx.params();
    const int from = int(p.integer("from"));
    const int to = mode_ == ScatterMode::Transmission ? from : int(p.integer("to"));
    if (from >= s.count() || to >= s.count())
      ctx.fail("needs surface " + std::to_string(std::max(from, to)) + " but the surface set has " +
               std::to_string(s.count()));
    const int w = hit->camera->width, h = hit->camera->height;
    const bool refraction = s.ior[from] != 1.0f;

    gl::Defines defines{{"NUM_SURFACES", std::to_string(s.count())},
                        {"MODE", std::to_string(int(mode_))},
                        {"REFRACTION", refraction ? "1" : "0"}};
    for (auto& d : environmentDefines(*env)) defines.push_back(d);
    for (auto& d : randomDefines(p.text("random"))) defines.push_back(d);
    auto program = ctx.gpu().shaders().compute("scatter.comp", defines, ctx.id());
    const GLuint prog = program->id();

    std::vector<float> alphaT, albedo;
    for (int k = 0; k < s.count(); ++k) {
      alphaT.push_back(float(sampling::focusWeight(s.q[k], s.threshold)));
      albedo.insert(albedo.end(), {s.color[k].x, s.color[k].y, s.color[k].z});
    }
    const float voxel = hit->volume->minVoxelWorld();
    bindVolume(prog, *hit->volume);
    bindEnvironment(prog, *env);
    bindRandom(prog, ctx.gpu(), ctx.run().seed, int(ctx.accumulatedFrames()));
    glBindTextureUnit(kUnitTransfer, tf->lut->id());
    gl::setUniform(prog, "uTransfer", kUnitTransfer);
    gl::setUniform(prog, "uSigmaScale", 1.0f / (tf->referenceStepVoxels * voxel));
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
    ctx.gpu().dispatch2D(prog, w, h);
    const bool reset = ctx.accumulatedFrames() == 0;
    auto out = std::make_shared<ImageResource>();
    out->texture = accOut_.add(ctx.gpu(), *frameOut_, reset, ctx.id());
    auto att = std::make_shared<ImageResource>();
    att->type = PortType::Scalar;
    att->texture = accAtt_.add(ctx.gpu(), *frameAtt_, reset, ctx.id());
    ctx.setOutput(outputName(), out);
    ctx.setOutput("attenuation", att);
    ctx.reportSamples("frames", accOut_.frames());
    ctx.reportSamples("primary", primary * accOut_.frames());
    if (mode_ == ScatterMode::Full) ctx.reportSamples("secondary", secondary);
  }

 private:
  std::string outputName() const {
    return mode_ == ScatterMode::Transmission ? "transmission" : "scatter";
  }
  ScatterMode mode_;
  std::shared_ptr<gl::Texture> frameOut_, frameAtt_;
  Accumulator accOut_, accAtt_;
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
  };
  if (mode != ScatterMode::Transmission) {
    d.params.push_back(intParam("to", 1, "the surface the transmitted ray scatters on", 0, 7));
    d.params.push_back(enumParam("miss", "environment", {"environment", "none"},
                                 "a ray that never meets 'to': the environment seen through the "
                                 "attenuation, or nothing"));
  }
  if (mode == ScatterMode::Full)
    d.params.insert(
        d.params.begin() + 1,
        intParam("secondary", 4, "rays per primary from the second surface", 1, 1 << 16));
  if (mode == ScatterMode::Full) d.sampleParams.push_back("secondary");
  d.inputs = {
      inputPort("hit", {PortType::Hit}, "FirstHit's G-buffer"),
      inputPort("environment", {PortType::Environment}, "the light"),
      inputPort("transfer", {PortType::Transfer}, "attenuation between the surfaces"),
  };
  const std::string out = mode == ScatterMode::Transmission ? "transmission" : "scatter";
  d.outputs = {{out, PortType::Color, "the layer"},
               {"attenuation", PortType::Scalar, "mean transmittance of the first leg"}};
  d.check = [mode](const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
    check(mode, n, p, diags);
  };
  d.checkLinks = [mode](const NodeSpec& n, const ParamView& p, const NodeDecl::Upstream& up,
                        Diagnostics& diags) { checkSurfaceCount(mode, n, p, up, diags); };
  d.create = [mode] { return std::make_unique<ScatterNode>(mode); };
  return d;
}

}  // namespace strata::nodes
