// Composite: an ordered layer stack, each with gain, blend mode and on/off; a background.
#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

class CompositeNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const auto& layers = ctx.inputs("layers");
    const ParamView& p = ctx.params();
    int w = 0, h = 0;
    for (const auto& l : layers)
      if (auto img = std::dynamic_pointer_cast<const ImageResource>(l.value)) {
        if (w == 0) {
          w = img->width();
          h = img->height();
        } else if (img->width() != w || img->height() != h) {
          ctx.fail("layer '" + l.sourceNode + "." + l.sourcePort + "' is " +
                   std::to_string(img->width()) + "x" + std::to_string(img->height()) +
                   ", the stack is " + std::to_string(w) + "x" + std::to_string(h));
        }
      }
    auto cam = ctx.input<CameraResource>("camera");
    if (w == 0 && cam) {
      w = cam->width;
      h = cam->height;
    }
    if (w == 0) ctx.fail("nothing to composite: no layers and no camera to size the image");

    auto out = std::make_shared<ImageResource>();
    out->texture = ctx.gpu().image(w, h, std::move(accum_));
    accumVariance_ = ctx.gpu().image(w, h, std::move(accumVariance_));
    bool anyVariance = false;
    auto program = ctx.gpu().shaders().compute("composite.comp", {}, ctx.id());
    const GLuint prog = program->id();
    glProgramUniform2i(prog, glGetUniformLocation(prog, "uImageSize"), w, h);
    gl::setUniform(prog, "uLayer", 1);
    gl::setUniform(prog, "uLayerVariance", 3);
    bindStorage(0, *out->texture);
    bindStorage(2, *accumVariance_);
    gl::setUniform(prog, "uOp", 0);
    ctx.gpu().dispatch2D(prog, w, h);
    for (const auto& l : layers) {
      if (!l.attrs.flag("enabled")) continue;
      auto img = std::dynamic_pointer_cast<const ImageResource>(l.value);
      if (!img) ctx.fail("layer '" + l.sourceNode + "." + l.sourcePort + "' has no image");
      const glm::vec3 gain = l.attrs.vec3("gain") * l.attrs.vec3("color");
      gl::setUniform(prog, "uOp", l.attrs.text("mode") == "multiply" ? 2 : 1);
      gl::setUniform(prog, "uGain", gain.x, gain.y, gain.z);
      bindImageTexture(1, *img->texture);
      bindImageTexture(3, img->variance ? *img->variance : *img->texture);
      gl::setUniform(prog, "uHasLayerVariance", img->variance ? 1 : 0);
      anyVariance = anyVariance || img->variance;
      ctx.gpu().dispatch2D(prog, w, h);
    }
    if (p.text("background") == "environment") {
      auto env = ctx.required<EnvironmentResource>("environment");
      if (!cam) ctx.fail("background: environment needs the 'camera' input");
      auto bg = ctx.gpu().shaders().compute("composite_background.comp", environmentDefines(*env),
                                            ctx.id());
      bindCamera(bg->id(), *cam);
      bindEnvironment(bg->id(), *env);
      bindStorage(0, *out->texture);
      ctx.gpu().dispatch2D(bg->id(), w, h);
    }
    accum_ = out->texture;
    // The composite is an estimate when a layer is one: its variance goes with it (Output's
    // `variance: true` writes it, strata compare subtracts it from a reference's errors).
    if (anyVariance) out->variance = accumVariance_;
    ctx.setOutput("image", out);
  }

 private:
  std::shared_ptr<gl::Texture> accum_, accumVariance_;
};

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  if (p.text("background") == "environment" && (!n.input("environment") || !n.input("camera")))
    diags.error(n.loc, n.id,
                "background: environment needs the 'environment' and 'camera' inputs (or use "
                "background: transparent)");
}

}  // namespace

NodeDecl compositeDecl() {
  NodeDecl d;
  d.type = "Composite";
  d.category = NodeCategory::Pass;
  d.doc =
      "Mixes layers in order. add: acc += gain·layer; multiply: acc *= 1 + gain·(layer − 1), "
      "so gain 1 multiplies by the layer and gain 0 removes it.";
  d.params = {
      enumParam("background", "transparent", {"transparent", "environment"},
                "what uncovered pixels show: nothing (alpha 0) or the environment"),
  };
  d.inputs = {
      multiInput("layers", {PortType::Color, PortType::Scalar}, "the stack, first to last",
                 {sliderRange(colorParam("gain", 1.0, "scale (number or [r, g, b])", 0, 1e6), 0, 4),
                  sliderRange(colorParam("color", 1.0, "tint (number or [r, g, b])", 0, 1e6), 0, 1),
                  enumParam("mode", "add", {"add", "multiply"}, "how the layer blends in"),
                  boolParam("enabled", true, "off: the layer is skipped")}),
      inputPort("environment", {PortType::Environment}, "background light", false),
      inputPort("camera", {PortType::Camera}, "background view (and image size)", false),
  };
  d.outputs = {{"image", PortType::Color, "the composite"}};
  d.check = check;
  d.create = [] { return std::make_unique<CompositeNode>(); };
  return d;
}

}  // namespace strata::nodes
