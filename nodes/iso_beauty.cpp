// IsoBeauty: local lighting of the first surface from the environment, as separate diffuse and
// specular layers (the paper's beauty pass). Normalization is stated in iso_beauty.comp.
#include "decl_helpers.h"
#include "exec/accumulator.h"
#include "exec/node_impl.h"
#include "nodes.h"
#include "sampling/paper_sampling.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

class IsoBeautyNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    auto hit = ctx.required<HitResource>("hit");
    auto env = ctx.required<EnvironmentResource>("environment");
    const SurfacesResource& s = *hit->surfaces;
    const ParamView& p = ctx.params();
    const int nd = int(p.integer("diffuse_samples"));
    const int ns = int(p.integer("specular_samples"));
    const int w = hit->camera->width, h = hit->camera->height;

    gl::Defines defines{{"NUM_SURFACES", std::to_string(s.count())},
                        {"ESTIMATOR", p.text("sampler") == "mis"          ? "2"
                                      : p.text("sampler") == "importance" ? "1"
                                                                          : "0"}};
    for (auto& d : environmentDefines(*env)) defines.push_back(d);
    for (auto& d : randomDefines(p.text("random"))) defines.push_back(d);
    auto program = ctx.gpu().shaders().compute("iso_beauty.comp", defines, ctx.id());
    const GLuint prog = program->id();

    std::vector<float> alpha, albedo;
    for (int k = 0; k < s.count(); ++k) {
      alpha.push_back(float(sampling::focusWeight(s.shininess[k], s.threshold)));
      albedo.insert(albedo.end(), {s.color[k].x, s.color[k].y, s.color[k].z});
    }
    gl::setUniformArray(prog, "uKd", s.kd);
    gl::setUniformArray(prog, "uKs", s.ks);
    gl::setUniformArray(prog, "uShininess", s.shininess);
    gl::setUniformArray(prog, "uAlpha", alpha);
    gl::setUniformArray3(prog, "uAlbedo", albedo);
    gl::setUniform(prog, "uDiffuseSamples", nd);
    gl::setUniform(prog, "uSpecularSamples", ns);
    const glm::vec3 eye = hit->camera->position;
    gl::setUniform(prog, "uEye", eye.x, eye.y, eye.z);
    bindHit(prog, *hit);
    bindEnvironment(prog, *env);
    if (p.text("sampler") == "mis") bindEnvironmentSampling(prog, *env);
    bindRandom(prog, ctx.gpu(), ctx.run().seed, int(ctx.accumulatedFrames()));

    frameDiffuse_ = ctx.gpu().image(w, h, std::move(frameDiffuse_));
    frameSpecular_ = ctx.gpu().image(w, h, std::move(frameSpecular_));
    bindStorage(0, *frameDiffuse_);
    bindStorage(1, *frameSpecular_);
    ctx.gpu().dispatch2D(prog, w, h);

    const bool reset = ctx.accumulatedFrames() == 0;
    auto diffuse = std::make_shared<ImageResource>();
    auto specular = std::make_shared<ImageResource>();
    diffuse->texture = accDiffuse_.add(ctx.gpu(), *frameDiffuse_, reset, ctx.id());
    specular->texture = accSpecular_.add(ctx.gpu(), *frameSpecular_, reset, ctx.id());
    ctx.setOutput("diffuse", diffuse);
    ctx.setOutput("specular", specular);
    ctx.reportSamples("frames", accDiffuse_.frames());
    ctx.reportSamples("diffuse_samples", nd * accDiffuse_.frames());
    ctx.reportSamples("specular_samples", ns * accDiffuse_.frames());
  }

 private:
  std::shared_ptr<gl::Texture> frameDiffuse_, frameSpecular_;
  Accumulator accDiffuse_, accSpecular_;
};

}  // namespace

NodeDecl isoBeautyDecl() {
  NodeDecl d;
  d.type = "IsoBeauty";
  d.category = NodeCategory::Pass;
  d.stochastic = true;
  d.sampleParams = {"diffuse_samples", "specular_samples"};
  d.doc =
      "Beauty pass of the first surface: diffuse and specular Phong lobes lit by the "
      "environment, each with its own sample count (paper, section 6).";
  d.params = {
      intParam("diffuse_samples", 8, "environment samples for the diffuse lobe", 1, 1 << 16),
      intParam("specular_samples", 16, "environment samples for the specular lobe", 1, 1 << 16),
      enumParam("sampler", "paper", {"paper", "importance", "mis"},
                "paper: uniform directions, sign fold (eq. 6), lobe focusing and weighting "
                "(eqs. 7–10); importance: cosine-weighted diffuse and exact Phong-lobe specular "
                "directions with their densities (unbiased, no threshold); mis: those combined "
                "with sampling the environment by its luminance (balance heuristic)"),
      randomParam(),
  };
  d.inputs = {
      inputPort("hit", {PortType::Hit}, "FirstHit's G-buffer"),
      inputPort("environment", {PortType::Environment}, "the light"),
  };
  d.outputs = {
      {"diffuse", PortType::Color, "diffuse layer"},
      {"specular", PortType::Color, "specular layer"},
  };
  d.create = [] { return std::make_unique<IsoBeautyNode>(); };
  return d;
}

}  // namespace strata::nodes
