// Environment: distant light from a lat-long HDR map, or a procedural uniform / gradient sky.
#include <cmath>
#include <filesystem>

#include "decl_helpers.h"
#include "environment_sampling.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "io/image_io.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

class EnvironmentNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    auto e = std::make_shared<EnvironmentResource>();
    e->intensity = float(p.number("intensity"));
    e->rotationDeg = float(p.number("rotate"));
    const std::string kind = p.text("kind");
    if (kind == "uniform") {
      e->kind = EnvironmentResource::Kind::Uniform;
      e->color = p.vec3("color");
    } else if (kind == "gradient") {
      e->kind = EnvironmentResource::Kind::Gradient;
      e->zenith = p.vec3("zenith");
      e->horizon = p.vec3("horizon");
      e->ground = p.vec3("ground");
    } else {
      e->kind = EnvironmentResource::Kind::Map;
      e->source = ctx.resolveInputPath(p.text("path"));
      // RGBA32F for the GL beside the file's pixels; both limits before a pixel is read.
      io::Image img;
      try {
        img = io::readImage(e->source, {ctx.gpu().info().max2DTextureSize, 16});
      } catch (const Error& err) {
        ctx.fail(err.what());
      }
      if (img.channels.size() < 3 && img.channels.size() != 1)
        ctx.fail(e->source + ": an environment needs RGB (or grey) channels");
      std::vector<float> rgba(size_t(img.width) * img.height * 4, 1.0f);
      const size_t nc = img.channels.size();
      for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
        for (size_t c = 0; c < 3; ++c) {
          const float v = img.pixels[i * nc + (nc >= 3 ? c : 0)];
          // Non-finite or negative radiance would poison every estimate that sees it.
          rgba[i * 4 + c] = std::isfinite(v) ? std::max(v, 0.0f) : 0.0f;
        }
      e->map =
          std::make_shared<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, img.width, img.height));
      ctx.gpu().countTexture();
      e->map->setFilter(GL_LINEAR, GL_CLAMP_TO_EDGE);
      glTextureParameteri(e->map->id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
      glTextureSubImage2D(e->map->id(), 0, 0, 0, img.width, img.height, GL_RGBA, GL_FLOAT,
                          rgba.data());
      buildEnvironmentSampling(*e, rgba, img.width, img.height, ctx.gpu());
    }
    ctx.setOutput("environment", e);
  }
};

// strata validate: the map's header against the memory budget (no GL: no texture limit).
void checkFiles(const NodeSpec& n, const ParamView& p, const std::string& dir, Diagnostics& diags) {
  if (p.text("kind") != "map" || !p.isSet("path")) return;
  std::filesystem::path f(p.text("path"));
  if (f.is_relative()) f = (std::filesystem::path(dir) / f).lexically_normal();
  try {
    io::checkImageLimits(f.string(), io::probeImage(f.string()), {0, 16});
  } catch (const Error& e) {
    diags.error(n.param("path") ? n.param("path")->loc : n.loc, n.id, e.what());
  }
}

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  if (p.text("kind") == "map" && !p.isSet("path"))
    diags.error(n.loc, n.id,
                "Environment of kind 'map' needs 'path' (a lat-long .exr or .hdr); or use "
                "kind: uniform or kind: gradient");
}

}  // namespace

NodeDecl environmentDecl() {
  NodeDecl d;
  d.type = "Environment";
  d.category = NodeCategory::Resource;
  d.doc = "Distant illumination. World is Z-up; maps use Blender's equirectangular layout.";
  d.params = {
      enumParam("kind", "map", {"map", "uniform", "gradient"},
                "map: a lat-long HDR image; uniform: constant radiance; gradient: sky to ground"),
      pathParam("path", "lat-long image (EXR, HDR, ...) for kind: map"),
      sliderRange(floatParam("intensity", 1.0, "radiance scale", 0, 1e6), 0, 8),
      floatParam("rotate", 0.0,
                 "degrees about the vertical axis, counter-clockwise seen from above (at 0 the "
                 "map's centre column lies along +X, as in Blender)",
                 -3600, 3600),
      colorParam("color", 1.0, "uniform: radiance"),
      colorParam("zenith", std::vector<double>{0.45, 0.6, 0.9}, "gradient: radiance straight up"),
      colorParam("horizon", std::vector<double>{1.0, 0.95, 0.9},
                 "gradient: radiance at the horizon"),
      colorParam("ground", std::vector<double>{0.25, 0.22, 0.2},
                 "gradient: radiance straight down"),
  };
  d.outputs = {{"environment", PortType::Environment, "the light"}};
  d.check = check;
  d.checkFiles = checkFiles;
  d.create = [] { return std::make_unique<EnvironmentNode>(); };
  return d;
}

}  // namespace strata::nodes
