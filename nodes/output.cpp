// Output: one multi-layer EXR per render (composite as bare R,G,B,A; other layers as
// <layer>.R/.G/.B, depth as depth.Z, normals as N.X/.Y/.Z) and an 8-bit sRGB PNG.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include "base/atomic_file.h"
#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "io/image_io.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

std::string sanitize(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  return s;
}

// The EXR layer name a link gets unless the graph names it: the port, or the node for a
// node's only output. Depth and normals take the names compositors look for.
std::string defaultLayerName(PortType type, const std::string& node, const std::string& port) {
  if (type == PortType::Depth) return "depth";
  if (type == PortType::Normal) return "N";
  if (type == PortType::Position) return "P";
  return sanitize(port == "image" || port == "ao" || port.empty() ? node : port);
}

std::vector<std::string> channelSuffixes(PortType type) {
  switch (type) {
    case PortType::Depth:
      return {"Z"};
    case PortType::Normal:
    case PortType::Position:
      return {"X", "Y", "Z"};
    default:
      return {"R", "G", "B"};
  }
}

float toSrgb(float linear) {
  const float x = std::isfinite(linear) ? std::clamp(linear, 0.0f, 1.0f) : 0.0f;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

// An 8-bit preview of one layer: colour through exposure and sRGB; data layers mapped so they
// can be looked at (normals and positions to 0.5 ± 0.5, depth normalized to its hit range).
io::Image toPng(const std::vector<float>& px, int w, int h, float scale, PortType type) {
  io::Image png;
  png.width = w;
  png.height = h;
  png.channels = {"R", "G", "B", "A"};
  png.pixels.resize(size_t(w) * h * 4);
  float lo = 1e30f, hi = -1e30f;
  if (type == PortType::Depth)
    for (size_t i = 0; i < size_t(w) * h; ++i)
      if (px[i * 4 + 3] > 0) {
        lo = std::min(lo, px[i * 4]);
        hi = std::max(hi, px[i * 4]);
      }
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    const float a = std::clamp(px[i * 4 + 3], 0.0f, 1.0f);
    for (int c = 0; c < 3; ++c) {
      const float v = px[i * 4 + c];
      float out;
      switch (type) {
        case PortType::Normal:
        case PortType::Position:
          out = a > 0 ? std::clamp(0.5f + 0.5f * v, 0.0f, 1.0f) : 0.0f;
          break;
        case PortType::Depth:
          out = a > 0 && hi > lo ? 1.0f - (px[i * 4] - lo) / (hi - lo) : 0.0f;
          break;
        case PortType::Scalar:
          out = toSrgb(v);
          break;
        default:
          out = toSrgb(v * scale);
      }
      png.pixels[i * 4 + c] = std::isfinite(out) ? out : 0.0f;
    }
    png.pixels[i * 4 + 3] = type == PortType::Color ? a : 1.0f;
  }
  return png;
}

std::string layerPng(const std::string& png, const std::string& layer) {
  const std::filesystem::path base(png);
  return (base.parent_path() / (base.stem().string() + "." + layer + ".png")).string();
}

class OutputNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    auto image = ctx.required<ImageResource>("image");
    const int w = image->width(), h = image->height();
    const std::vector<float> beauty = image->texture->readRgba();

    io::Image exr;
    exr.width = w;
    exr.height = h;
    exr.channels = {"R", "G", "B", "A"};
    exr.floatChannel = {false, false, false, false};
    struct Layer {
      std::vector<float> px;
      size_t n;
      std::string name;
      PortType type;
    };
    std::vector<Layer> layers;
    std::vector<LayerSource> sources;
    for (const auto& l : ctx.inputs("layers"))
      sources.push_back(
          {l.attrs.isSet("name") ? l.attrs.text("name") : "", l.type, l.sourceNode, l.sourcePort});
    const std::vector<std::string> names = layerNames(sources);
    size_t index = 0;
    for (const auto& l : ctx.inputs("layers")) {
      const std::string name = names[index++];
      auto img = std::dynamic_pointer_cast<const ImageResource>(l.value);
      if (!img) ctx.fail("layer '" + l.sourceNode + "." + l.sourcePort + "' has no image");
      if (img->width() != w || img->height() != h)
        ctx.fail("layer '" + l.sourceNode + "." + l.sourcePort + "' is not the image's size");
      const auto suffixes = channelSuffixes(l.type);
      // Half for colour; float where precision matters (depth, positions, normals).
      const bool wantFloat =
          l.type == PortType::Depth || l.type == PortType::Position || l.type == PortType::Normal;
      for (const auto& s : suffixes) {
        exr.channels.push_back(name + "." + s);
        exr.floatChannel.push_back(wantFloat);
      }
      layers.push_back({img->texture->readRgba(), suffixes.size(), name, l.type});
      // Beside the layer, its variance as an estimate (float: variances span many decades).
      if (l.attrs.flag("variance")) {
        if (!img->variance)
          ctx.fail("layer '" + l.sourceNode + "." + l.sourcePort +
                   "' carries no variance (only stochastic passes and Denoise do): remove "
                   "'variance: true'");
        for (const char* s : {"R", "G", "B"}) {
          exr.channels.push_back(name + "_var." + s);
          exr.floatChannel.push_back(true);
        }
        layers.push_back({img->variance->readRgba(), 3, name + "_var", PortType::Color});
      }
    }
    const size_t nc = exr.channels.size();
    exr.pixels.resize(size_t(w) * h * nc);
    for (size_t i = 0; i < size_t(w) * h; ++i) {
      float* o = &exr.pixels[i * nc];
      for (int c = 0; c < 4; ++c) *o++ = beauty[i * 4 + c];
      for (const auto& l : layers)
        for (size_t c = 0; c < l.n; ++c) *o++ = l.px[i * 4 + c];
    }
    exr.attributes["strata:graph"] = ctx.run().graphName;
    exr.attributes["strata:seed"] = std::to_string(ctx.run().seed);
    std::string samples;
    for (const auto& [k, v] : ctx.upstreamSamples())
      samples += (samples.empty() ? "" : " ") + k + "=" + std::to_string(v);
    exr.attributes["strata:samples"] = samples;
    // What rendered it and under which limits: the driver's measured loop limit (0: none) and
    // the budgets its passes' chunks were planned with (strata info).
    const gl::ContextInfo& gl = ctx.gpu().info();
    exr.attributes["strata:gl_renderer"] = gl.renderer;
    exr.attributes["strata:loop_limit"] = std::to_string(gl.loopLimit);
    const WorkBudget budget = ctx.run().clampWorkToDriver
                                  ? effectiveBudget(ctx.run().work, gl.loopLimit)
                                  : ctx.run().work;
    exr.attributes["strata:work_budget"] = "loop=" + std::to_string(budget.loopPasses) +
                                           " dispatch=" + std::to_string(budget.dispatchPasses);
    // Facts for the header: the volume's orientation, a Denoise's filter settings, per node.
    for (const auto& [k, v] : ctx.upstreamNotes()) exr.attributes["strata:" + k] = v;
    for (const auto& [k, v] : ctx.run().header) exr.attributes["strata:" + k] = v;

    // Check both destinations before writing either, so a bad one leaves no file at all.
    std::vector<std::string> targets;
    if (p.isSet("path")) targets.push_back(ctx.resolveOutputPath(p.text("path")));
    if (p.isSet("png")) targets.push_back(ctx.resolveOutputPath(p.text("png")));
    const bool layerPngs = p.isSet("png") && p.flag("png_layers");
    for (const auto& t : targets) {
      const auto dir = std::filesystem::path(t).parent_path();
      requireWritableDirectory(dir.empty() ? "." : dir.string());
    }
    if (p.isSet("path")) {
      io::writeImage(targets.front(), exr);
      ctx.reportFile(targets.front());
    }
    if (p.isSet("png")) {
      const float scale = std::exp2(float(p.number("exposure")));
      io::writeImage(targets.back(), toPng(beauty, w, h, scale, PortType::Color));
      ctx.reportFile(targets.back());
      if (layerPngs) {
        for (const auto& l : layers) {
          const std::string path = layerPng(targets.back(), l.name);
          io::writeImage(path, toPng(l.px, w, h, scale, l.type));
          ctx.reportFile(path);
        }
      }
    }
  }
};

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  if (!p.isSet("path") && !p.isSet("png"))
    diags.error(n.loc, n.id, "Output needs 'path' (an .exr) and/or 'png'");
  if (p.isSet("path") && std::filesystem::path(p.text("path")).extension() != ".exr")
    diags.error(n.param("path")->loc, n.id, "'path' is the multi-layer EXR: it must end in .exr");
  if (p.isSet("png") && std::filesystem::path(p.text("png")).extension() != ".png")
    diags.error(n.param("png")->loc, n.id, "'png' must end in .png");
  std::set<std::string> names;
  if (const InputSpec* in = n.input("layers"))
    for (const auto& c : in->links) {
      std::string name;
      for (const auto& a : c.attrs)
        if (a.name == "name") name = std::get<std::string>(a.value);
      if (name.empty()) continue;
      if (name != sanitize(name) || name == "R" || name == "G" || name == "B" || name == "A")
        diags.error(c.from.loc, n.id, "layer name '" + name + "' must use letters, digits and _");
      if (!names.insert(name).second)
        diags.error(c.from.loc, n.id, "two layers are named '" + name + "'");
    }
}

}  // namespace

// The EXR layer name of each link: its `name`, else the port ("diffuse", "ao"); where two
// links would share one, both take node_port instead.
std::vector<std::string> layerNames(const std::vector<LayerSource>& links) {
  std::vector<std::string> names;
  for (const auto& l : links)
    names.push_back(!l.name.empty() ? l.name : defaultLayerName(l.type, l.node, l.port));
  // Count on the names as they were: renaming the first of a pair must not leave the second
  // looking unique.
  const std::vector<std::string> given = names;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!links[i].name.empty()) continue;
    if (std::count(given.begin(), given.end(), given[i]) > 1 || given[i] == "R" || given[i] == "A")
      names[i] = sanitize(links[i].node + "_" + links[i].port);
  }
  return names;
}

std::vector<std::string> outputFiles(const NodeSpec& out, const Graph& g, const Registry& reg) {
  const NodeDecl* decl = reg.find(out.type);
  if (!decl || decl->type != "Output") return {};
  const ParamView p(decl->params, out.params);
  std::vector<std::string> files;
  if (p.isSet("path")) files.push_back(p.text("path"));
  if (!p.isSet("png")) return files;
  files.push_back(p.text("png"));
  if (!p.flag("png_layers")) return files;
  std::vector<LayerSource> sources;
  if (const InputSpec* in = out.input("layers"))
    for (const auto& c : in->links) {
      const NodeSpec* src = g.find(c.from.node);
      const NodeDecl* sd = src ? reg.find(src->type) : nullptr;
      if (!sd || sd->outputs.empty()) continue;
      const OutputDecl* port = c.from.port.empty() ? &sd->outputs[0] : sd->output(c.from.port);
      if (!port) continue;
      std::string name;
      for (const auto& a : c.attrs)
        if (a.name == "name") name = std::get<std::string>(a.value);
      sources.push_back({name, port->type, c.from.node, port->name});
    }
  const std::string png = files.back();
  for (const auto& name : layerNames(sources)) files.push_back(layerPng(png, name));
  return files;
}

NodeDecl outputDecl() {
  NodeDecl d;
  d.type = "Output";
  d.category = NodeCategory::Output;
  d.doc =
      "Writes the composite and any further layers to one multi-layer EXR, and an sRGB PNG. "
      "Relative paths go to the render's output folder (-o), else beside the graph.";
  d.params = {
      pathParam("path", "multi-layer EXR file"),
      pathParam("png", "8-bit sRGB PNG of the composite"),
      floatParam("exposure", 0.0, "PNG exposure in stops", -20, 20),
      boolParam("png_layers", false, "also write each layer as <png>.<layer>.png (previews)"),
  };
  d.inputs = {
      inputPort("image", {PortType::Color}, "the beauty (bare R, G, B, A)"),
      multiInput("layers",
                 {PortType::Color, PortType::Scalar, PortType::Depth, PortType::Normal,
                  PortType::Position},
                 "extra EXR layers",
                 {stringParam("name", Value{}, "EXR layer name (default: the port's)"),
                  boolParam("variance", false,
                            "also write the layer's variance as an estimate, as <name>_var "
                            "(stochastic passes and Denoise carry one)")}),
  };
  d.check = check;
  d.create = [] { return std::make_unique<OutputNode>(); };
  return d;
}

}  // namespace strata::nodes
