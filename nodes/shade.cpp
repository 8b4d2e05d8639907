// Shade: deterministic headlight Phong of the first surface. No environment, no samples: the
// cheapest look strata has, the counterpart of a classic shaded isosurface ray caster.
#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "nodes.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

class ShadeNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    auto hit = ctx.required<HitResource>("hit");
    const SurfacesResource& s = *hit->surfaces;
    const ParamView& p = ctx.params();
    const int w = hit->camera->width, h = hit->camera->height;
    auto program = ctx.gpu().shaders().compute(
        "shade.comp", {{"NUM_SURFACES", std::to_string(s.count())}}, ctx.id());
    const GLuint prog = program->id();
    std::vector<float> albedo;
    for (int k = 0; k < s.count(); ++k)
      albedo.insert(albedo.end(), {s.color[k].x, s.color[k].y, s.color[k].z});
    gl::setUniformArray3(prog, "uAlbedo", albedo);
    gl::setUniform(prog, "uAmbient", float(p.number("ambient")));
    gl::setUniform(prog, "uDiffuse", float(p.number("diffuse")));
    gl::setUniform(prog, "uSpecular", float(p.number("specular")));
    gl::setUniform(prog, "uShininess", float(p.number("shininess")));
    const glm::vec3 eye = hit->camera->position;
    gl::setUniform(prog, "uEye", eye.x, eye.y, eye.z);
    bindHit(prog, *hit);
    auto out = std::make_shared<ImageResource>();
    out->texture = ctx.gpu().image(w, h, std::move(image_));
    bindStorage(0, *out->texture);
    ctx.gpu().dispatch2D(prog, w, h);
    image_ = out->texture;
    ctx.setOutput("image", out);
  }

 private:
  std::shared_ptr<gl::Texture> image_;
};

}  // namespace

NodeDecl shadeDecl() {
  NodeDecl d;
  d.type = "Shade";
  d.category = NodeCategory::Pass;
  d.doc =
      "Headlight Phong of the first surface, without sampling or environment: albedo · "
      "(ambient + diffuse · n·l) + specular · (r·v)^shininess, the light at the eye. The "
      "cheapest look, for fast previews and comparisons with classic ray casters.";
  d.params = {
      floatParam("ambient", 0.2, "light everywhere, times the surface colour", 0, 10),
      floatParam("diffuse", 0.8, "headlight diffuse, times the surface colour", 0, 10),
      floatParam("specular", 0.3, "headlight highlight (white)", 0, 10),
      sliderRange(floatParam("shininess", 20.0, "Phong exponent of the highlight", 0, 1e6), 0, 200),
  };
  d.inputs = {inputPort("hit", {PortType::Hit}, "FirstHit's G-buffer")};
  d.outputs = {{"image", PortType::Color, "the shaded surface"}};
  d.create = [] { return std::make_unique<ShadeNode>(); };
  return d;
}

}  // namespace strata::nodes
