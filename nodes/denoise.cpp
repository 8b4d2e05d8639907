// Denoise: an edge-avoiding à-trous filter (Dammertz et al. 2010) over any Color or Scalar
// layer, guided by FirstHit's G-buffer and steered by the layer's variance as an estimate
// (Schied et al. 2017). It sits on one layer, so the Composite still re-balances denoised
// layers without re-running anything upstream.
#include <cstdio>
#include <functional>
#include <set>

#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "nodes.h"
#include "shader_bindings.h"

namespace strata::nodes {

namespace {

constexpr int kMaxIterations = 10;
// Sinkhorn iterations per level (denoise_balance.comp): enough that the filter keeps a layer's
// mean within 1% under a sun (tests/denoise_sun_test.cpp).
constexpr int kBalanceIterations = 3;

class DenoiseNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    auto layer = ctx.required<ImageResource>("layer");
    auto hit = ctx.required<HitResource>("hit");
    auto albedo = ctx.input<ImageResource>("albedo");
    const auto& link = ctx.inputs("layer").front();
    const std::string layerName = link.sourceNode + "." + link.sourcePort;
    const int w = layer->width(), h = layer->height();
    if (w != hit->camera->width || h != hit->camera->height)
      ctx.fail("layer '" + layerName + "' is " + std::to_string(w) + "x" + std::to_string(h) +
               " but the hit bundle is " + std::to_string(hit->camera->width) + "x" +
               std::to_string(hit->camera->height) +
               ": a Denoise needs the G-buffer the layer was rendered with");
    if (const auto from = layer->hit.lock(); from && from != hit)
      ctx.fail("layer '" + layerName +
               "' was rendered from another FirstHit than the hit bundle: a Denoise needs the "
               "G-buffer the layer was rendered with");
    if (albedo && (albedo->width() != w || albedo->height() != h))
      ctx.fail("albedo is " + std::to_string(albedo->width()) + "x" +
               std::to_string(albedo->height()) + ", the layer " + std::to_string(w) + "x" +
               std::to_string(h));

    const ParamView& p = ctx.params();
    const int iterations = int(p.integer("iterations"));
    const bool ownVariance = layer->variance && p.text("variance") == "layer";
    auto& gpu = ctx.gpu();
    for (auto* t : {&color_[0], &color_[1], &variance_[0], &variance_[1], &gradient_, &guide_,
                    &steer_, &balance_[0], &balance_[1]})
      *t = gpu.image(w, h, std::move(*t));

    auto bindWeights = [&](GLuint prog) {
      glProgramUniform2i(prog, glGetUniformLocation(prog, "uImageSize"), w, h);
      gl::setUniform(prog, "uSigmaNormal", float(p.number("sigma_normal")));
      gl::setUniform(prog, "uSigmaDepth", float(p.number("sigma_depth")));
    };
    auto bindInput = [&](GLuint prog, int unit, const char* name, const gl::Texture& t) {
      gl::setUniform(prog, name, unit);
      bindImageTexture(unit, t);
    };

    {
      auto program = gpu.shaders().compute("denoise_prepare.comp", {}, ctx.id());
      const GLuint prog = program->id();
      bindWeights(prog);
      bindInput(prog, 1, "uPosition", *hit->position);
      bindInput(prog, 2, "uNormal", *hit->normal);
      bindInput(prog, 3, "uDepth", *hit->depth);
      bindInput(prog, 4, "uLayer", *layer->texture);
      bindInput(prog, 5, "uLayerVariance", ownVariance ? *layer->variance : *layer->texture);
      bindInput(prog, 6, "uAlbedo", albedo ? *albedo->texture : *layer->texture);
      gl::setUniform(prog, "uHasVariance", ownVariance ? 1 : 0);
      gl::setUniform(prog, "uHasAlbedo", albedo ? 1 : 0);
      gl::setUniform(prog, "uFirefly", float(p.number("firefly")));
      bindStorage(0, *color_[0]);
      bindStorage(1, *variance_[0]);
      bindStorage(2, *gradient_);
      bindStorage(3, *guide_);
      gpu.dispatch2D(prog, w, h);
    }
    int cur = 0;
    if (iterations > 0) {
      auto steer = gpu.shaders().compute("denoise_steer.comp", {}, ctx.id());
      auto weights = gpu.shaders().compute("denoise_weights.comp", {}, ctx.id());
      auto balance = gpu.shaders().compute("denoise_balance.comp", {}, ctx.id());
      auto atrous = gpu.shaders().compute("denoise_atrous.comp", {}, ctx.id());
      const GLsizeiptr weightBytes = GLsizeiptr(w) * h * 6 * sizeof(GLuint);
      if (weightBytes_ != weightBytes) {
        GLuint id = 0;
        glCreateBuffers(1, &id);
        weights_ = gl::Buffer(id);
        glNamedBufferStorage(id, weightBytes, nullptr, 0);
        weightBytes_ = weightBytes;
      }
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, weights_.id());
      for (GLuint prog : {steer->id(), weights->id(), balance->id(), atrous->id()}) {
        bindWeights(prog);
        gl::setUniform(prog, "uSigmaLuminance", float(p.number("sigma_luminance")));
      }
      for (int i = 0; i < iterations; ++i) {
        auto bindLevel = [&](GLuint prog, int balanceIn) {
          bindInput(prog, 4, "uColor", *color_[cur]);
          bindInput(prog, 5, "uVariance", *variance_[cur]);
          bindInput(prog, 6, "uGradient", *gradient_);
          bindInput(prog, 7, "uGuide", *guide_);
          bindInput(prog, 8, "uSteer", *steer_);
          bindInput(prog, 9, "uBalance", balanceIn >= 0 ? *balance_[balanceIn] : *steer_);
          gl::setUniform(prog, "uHasBalance", balanceIn >= 0 ? 1 : 0);
          gl::setUniform(prog, "uStep", 1 << i);
        };
        bindLevel(steer->id(), -1);
        bindStorage(0, *steer_);
        gpu.dispatch2D(steer->id(), w, h);
        bindLevel(weights->id(), -1);
        gpu.dispatch2D(weights->id(), w, h);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        int d = -1;  // d = 1 before the first balancing iteration
        for (int b = 0; b < kBalanceIterations; ++b) {
          bindLevel(balance->id(), d);
          const int next = d == 0 ? 1 : 0;
          bindStorage(0, *balance_[next]);
          gpu.dispatch2D(balance->id(), w, h);
          d = next;
        }
        bindLevel(atrous->id(), d);
        bindStorage(0, *color_[1 - cur]);
        bindStorage(1, *variance_[1 - cur]);
        gpu.dispatch2D(atrous->id(), w, h);
        cur = 1 - cur;
      }
    }
    auto out = std::make_shared<ImageResource>();
    auto var = std::make_shared<ImageResource>();
    out_ = gpu.image(w, h, std::move(out_));
    outVariance_ = gpu.image(w, h, std::move(outVariance_));
    {
      auto program = gpu.shaders().compute("denoise_finish.comp", {}, ctx.id());
      const GLuint prog = program->id();
      glProgramUniform2i(prog, glGetUniformLocation(prog, "uImageSize"), w, h);
      bindInput(prog, 4, "uColor", *color_[cur]);
      bindInput(prog, 5, "uVariance", *variance_[cur]);
      bindInput(prog, 6, "uAlbedo", albedo ? *albedo->texture : *layer->texture);
      bindInput(prog, 7, "uLayerVariance", ownVariance ? *layer->variance : *layer->texture);
      gl::setUniform(prog, "uHasAlbedo", albedo ? 1 : 0);
      gl::setUniform(prog, "uHasVariance", ownVariance ? 1 : 0);
      bindStorage(0, *out_);
      bindStorage(1, *outVariance_);
      gpu.dispatch2D(prog, w, h);
    }
    out->texture = out_;
    out->type = layer->type;
    out->variance = outVariance_;
    out->hit = hit;
    var->texture = outVariance_;
    var->type = PortType::Color;
    var->hit = hit;
    ctx.setOutput("image", out);
    ctx.setOutput("variance", var);

    char settings[256];
    std::snprintf(settings, sizeof settings,
                  "a-trous layer=%s iterations=%d sigma_luminance=%g sigma_normal=%g "
                  "sigma_depth=%g firefly=%g variance=%s albedo=%s",
                  layerName.c_str(), iterations, p.number("sigma_luminance"),
                  p.number("sigma_normal"), p.number("sigma_depth"), p.number("firefly"),
                  ownVariance ? "layer" : "spatial",
                  albedo ? (ctx.inputs("albedo").front().sourceNode + "." +
                            ctx.inputs("albedo").front().sourcePort)
                               .c_str()
                         : "none");
    ctx.reportNote("denoise", settings);
  }

 private:
  std::shared_ptr<gl::Texture> color_[2], variance_[2], gradient_, guide_, steer_, balance_[2],
      out_, outVariance_;
  gl::Buffer weights_;  // one level's weights (denoise_weights.comp), 24 bytes per pixel
  GLsizeiptr weightBytes_ = 0;
};

// The nodes `n` depends on, as far as single links say (a multi input with more than one link
// makes the walk incomplete: `complete` turns false).
void ancestors(const NodeSpec& n, const NodeDecl::Upstream& upstream,
               std::set<const NodeSpec*>& seen, bool& complete) {
  for (const auto& in : n.inputs) {
    if (in.links.size() > 1) complete = false;
    const NodeSpec* src = upstream(n, in.name);
    if (src && seen.insert(src).second) ancestors(*src, upstream, seen, complete);
  }
}

// "WxH" of the Camera a node reads through its `camera` input, or "" when it has none.
std::string cameraSize(const NodeSpec& n, const NodeDecl::Upstream& upstream) {
  const NodeSpec* cam = upstream(n, "camera");
  const NodeDecl* d = cam ? builtinRegistry().find(cam->type) : nullptr;
  if (!d || !d->param("width")) return "";
  const ParamView p(d->params, cam->params);
  return std::to_string(p.integer("width")) + "x" + std::to_string(p.integer("height"));
}

void checkLinks(const NodeSpec& n, const ParamView&, const NodeDecl::Upstream& upstream,
                Diagnostics& diags) {
  const NodeSpec* layer = upstream(n, "layer");
  const NodeSpec* hit = upstream(n, "hit");
  if (!layer || !hit) return;
  std::set<const NodeSpec*> up{layer};
  bool complete = true;
  ancestors(*layer, upstream, up, complete);
  if (up.count(hit) || !complete) return;  // an incomplete walk leaves it to the run
  std::string why = "the layer '" + n.input("layer")->links.front().from.text() +
                    "' does not descend from '" + hit->id +
                    "', the FirstHit of input 'hit': the filter must be guided by the G-buffer "
                    "the layer was rendered with";
  std::string hitSize = cameraSize(*hit, upstream), layerSize;
  for (const NodeSpec* a : up)
    if (layerSize.empty() && a != hit) layerSize = cameraSize(*a, upstream);
  if (!hitSize.empty() && !layerSize.empty() && hitSize != layerSize)
    why += " (the hit bundle is " + hitSize + ", the layer " + layerSize + ")";
  std::string hits;
  for (const NodeSpec* a : up)
    if (const NodeDecl* d = builtinRegistry().find(a->type))
      for (const auto& o : d->outputs)
        if (o.type == PortType::Hit) hits += (hits.empty() ? "" : ", ") + a->id + "." + o.name;
  if (!hits.empty()) why += "; link 'hit' to " + hits;
  diags.error(n.input("hit")->links.front().from.loc, n.id, why);
}

}  // namespace

NodeDecl denoiseDecl() {
  NodeDecl d;
  d.type = "Denoise";
  d.category = NodeCategory::Pass;
  d.doc =
      "Filters one Color or Scalar layer with an edge-avoiding à-trous wavelet (Dammertz 2010) "
      "guided by FirstHit's G-buffer: never across surfaces (surface id), depth "
      "discontinuities or silhouettes, and steered by the layer's variance as an estimate "
      "(Schied 2017): the layer's own where its pass measured it, else its neighbourhood's. "
      "Deterministic; an optional albedo is divided out before and multiplied back after.";
  d.params = {
      intParam("iterations", 5,
               "à-trous levels (holes of 1, 2, 4, ... pixels: 5 reach ±62 px); fewer keep more "
               "detail (a view-dependent specular layer wants fewer)",
               0, kMaxIterations),
      floatParam("sigma_luminance", 8.0,
                 "luminance tolerance in standard deviations of the estimate: larger smooths "
                 "more, smaller keeps more shading detail",
                 0, 1e6),
      floatParam("sigma_normal", 32.0,
                 "normal weight (n_p · n_q)^sigma_normal: larger keeps shading that follows "
                 "the normals (a narrow specular lobe) apart, smaller smooths bumpy surfaces",
                 0, 1e6),
      floatParam("sigma_depth", 1.0,
                 "depth tolerance in units of what the local depth gradient predicts", 0, 1e6),
      floatParam("firefly", 0.0,
                 "> 0: clamp each pixel's luminance to the mean + k·σ of its 5×5 neighbours on "
                 "the same surface (k = this) before filtering: removes rare bright samples at "
                 "the cost of some energy (bias); 0: off",
                 0, 1e6),
      enumParam("variance", "layer", {"layer", "spatial"},
                "what steers the filter: the layer's own variance where its pass measured one "
                "(else the neighbourhood's), or always the neighbourhood's spread"),
  };
  d.inputs = {
      inputPort("layer", {PortType::Color, PortType::Scalar}, "the layer to filter"),
      inputPort("hit", {PortType::Hit}, "the G-buffer the layer was rendered with"),
      inputPort("albedo", {PortType::Color},
                "divided out before filtering and multiplied back after (FirstHit's albedo for a "
                "diffuse layer), so texture detail is not blurred",
                false),
  };
  d.outputs = {
      {"image", PortType::Color, "the filtered layer"},
      {"variance", PortType::Color,
       "the filter's estimate of the filtered layer's variance (rgb), as if its taps' errors "
       "were independent; a = passes of history"},
  };
  d.checkLinks = checkLinks;
  d.create = [] { return std::make_unique<DenoiseNode>(); };
  return d;
}

}  // namespace strata::nodes
