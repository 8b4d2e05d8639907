// IsoBeauty: local lighting of the first surface from the environment, as separate diffuse and
// specular layers (the paper's beauty pass). Normalization is stated in iso_beauty.comp.
#include "decl_helpers.h"
#include "exec/accumulator.h"
#include "exec/chunked_work.h"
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
                                                                          : "0"},
                        {"WORK_SLOTS", "7"}};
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
    bindRandom(prog, ctx.gpu(), ctx.run().seed, int(ctx.sampleIndex()));

    frameDiffuse_ = ctx.gpu().image(w, h, std::move(frameDiffuse_));
    frameSpecular_ = ctx.gpu().image(w, h, std::move(frameSpecular_));
    varDiffuse_ = ctx.gpu().image(w, h, std::move(varDiffuse_));
    varSpecular_ = ctx.gpu().image(w, h, std::move(varSpecular_));
    bindStorage(0, *frameDiffuse_);
    bindStorage(1, *frameSpecular_);
    bindStorage(2, *varDiffuse_);
    bindStorage(3, *varSpecular_);
    // Diffuse samples, then specular ones: each an environment lookup, no march.
    WorkShape shape{w, h, int64_t(nd) + ns, 1, 16, "an environment sample"};
    work_.run(ctx, prog, shape);

    auto layer = [&](Accumulator& acc, const gl::Texture& frame, const gl::Texture& var,
                     const char* port) {
      const Estimate e = acc.add(ctx.gpu(), frame, &var, ctx.history(port), hit, ctx.id());
      auto img = std::make_shared<ImageResource>();
      img->texture = e.mean;
      img->variance = e.variance;
      img->hit = hit;
      ctx.setOutput(port, img);
    };
    layer(accDiffuse_, *frameDiffuse_, *varDiffuse_, "diffuse");
    layer(accSpecular_, *frameSpecular_, *varSpecular_, "specular");
    ctx.reportSamples("passes", accDiffuse_.frames());
    ctx.reportSamples("diffuse_samples", nd * accDiffuse_.frames());
    ctx.reportSamples("specular_samples", ns * accDiffuse_.frames());
  }

 private:
  std::shared_ptr<gl::Texture> frameDiffuse_, frameSpecular_, varDiffuse_, varSpecular_;
  ChunkedWork work_{7};  // partial sums between chunks: iso_beauty.comp's header lists them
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
      viewHistoryParam(),
  };
  d.inputs = {
      inputPort("hit", {PortType::Hit}, "FirstHit's G-buffer"),
      inputPort("environment", {PortType::Environment}, "the light"),
  };
  // Diffuse light at a surface point does not depend on where it is seen from; the specular
  // lobe follows the view.
  d.outputs = {
      {"diffuse", PortType::Color, "diffuse layer", ViewReuse::Reproject},
      {"specular", PortType::Color, "specular layer", ViewReuse::Bounded},
  };
  d.historyParam = "view_history";
  d.create = [] { return std::make_unique<IsoBeautyNode>(); };
  return d;
}

}  // namespace strata::nodes
