#include "measure/tradeoff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include <unistd.h>

#include "base/atomic_file.h"
#include "exec/executor.h"
#include "graph/compiler.h"
#include "io/image_io.h"
#include "nodes.h"

namespace strata::app {

namespace {

// What one row measures: a pass's output (its sample counts swept alone) or a Composite's
// image (every pass swept together).
struct Subject {
  std::string node, port;
  std::vector<std::string> passes;  // whose sample parameters the sweep sets
  bool composite = false;
  std::vector<std::pair<std::string, std::string>> sets;  // param → value on `node` (samplers)
  std::string variant;                                    // "importance/r2", for the name
  std::string cache;       // with --light-cache: the LightCache node added for `node`, else ""
  std::string denoiseHit;  // --denoised: measure node.port through a Denoise guided by this
};

// The LightCache node a --light-cache curve adds for pass `n`: built from what the pass reads
// (the volume through its hit's FirstHit), and linked to the pass's light_cache input.
std::string lightCacheId(const std::string& pass) {
  return pass + "_light_cache";
}

void addLightCache(Graph& g, const std::string& passId) {
  NodeSpec* pass = g.find(passId);
  const InputSpec* hitIn = pass->input("hit");
  const NodeSpec* hit =
      hitIn && !hitIn->links.empty() ? g.find(hitIn->links[0].from.node) : nullptr;
  NodeSpec cache;
  cache.id = lightCacheId(passId);
  cache.type = "LightCache";
  auto link = [&](const std::string& input, const InputSpec* from) {
    if (from && !from->links.empty()) cache.inputRef(input).links = {from->links[0]};
  };
  link("volume", hit ? hit->input("volume") : nullptr);
  link("transfer", pass->input("transfer"));
  link("environment", pass->input("environment"));
  pass->inputRef("light_cache").links = {Connection{LinkRef{cache.id, "cache", {}}, {}}};
  g.nodes.push_back(std::move(cache));
}

// --denoised: what a subject measures is a Denoise (default settings) of the layer, added to
// the graph under this id; the reference stays the layer itself, so the error splits into
// what the filter takes away (bias) and the noise it leaves (standard deviation).
const char* const kDenoised = "__denoised";

void applySets(Graph& g, const Subject& s) {
  for (const auto& [param, value] : s.sets) g.find(s.node)->setParam(param, value);
  if (!s.cache.empty() && !g.find(s.cache)) addLightCache(g, s.node);
  if (s.denoiseHit.empty()) return;
  NodeSpec d;
  d.id = kDenoised;
  d.type = "Denoise";
  d.inputRef("layer").links.push_back({*LinkRef::parse(s.node + "." + s.port), {}});
  d.inputRef("hit").links.push_back({*LinkRef::parse(s.denoiseHit), {}});
  g.nodes.push_back(d);
}

// The node and port whose image a subject measures.
std::pair<std::string, std::string> measured(const Subject& s) {
  return s.denoiseHit.empty() ? std::pair{s.node, s.port}
                              : std::pair<std::string, std::string>{kDenoised, "image"};
}

struct Row {
  std::string subject;
  int count = 0;
  double gpuMs = 0, rmse = 0, relMse = 0, bias = 0, stddev = 0;
};

void setCounts(Graph& g, const Registry& reg, const std::vector<std::string>& passes, int count) {
  for (const auto& id : passes) {
    NodeSpec* n = g.find(id);
    for (const auto& p : reg.find(n->type)->sampleParams) n->setParam(p, int64_t(count));
  }
}

// GPU time of each light cache's last build (by node id): the executor keeps a cache across
// seeds and counts, and every point still pays for it in full.
using BuildTimes = std::map<std::string, double>;

// Runs the subject `runs` times (progressive accumulation passes) with `seed`; returns its
// image and the GPU time of the passes it swept plus the composite, summed over runs (plus its
// light cache's build, once).
std::vector<float> render(Executor& ex, const Graph& g, const Subject& s, uint32_t seed, int runs,
                          double& gpuMs, BuildTimes& cacheBuildMs) {
  const auto [node, port] = measured(s);
  CompileOptions opts;
  opts.roots = {node};
  opts.requireOutput = false;
  ex.setGraph(g, opts);
  gpuMs = 0;
  RunSettings rs;
  rs.seed = seed;
  rs.graphDir = g.directory();
  rs.writeOutputs = false;
  for (int f = 0; f < runs; ++f) {
    rs.frame = f;
    const RunReport r = ex.run(rs);
    for (const auto& t : r.nodes) {
      if (t.executed && !s.cache.empty() && t.id == s.cache) cacheBuildMs[s.cache] = t.gpuMs;
      if (t.executed &&
          (std::find(s.passes.begin(), s.passes.end(), t.id) != s.passes.end() || t.id == node))
        gpuMs += t.gpuMs;
    }
  }
  if (!s.cache.empty() && g.find(s.cache)) gpuMs += cacheBuildMs[s.cache];
  auto img = std::dynamic_pointer_cast<const ImageResource>(ex.output(node, port));
  if (!img) throw Error("'" + node + "." + port + "' gave no image");
  return img->texture->readRgba();
}

// The reference layer for a subject from an EXR strata wrote: the main RGBA for the
// composite the Output shows, else a layer named after the port, the node or node_port.
std::vector<float> referenceFromFile(const io::Image& exr, const Subject& s, bool mainImage, int w,
                                     int h) {
  if (exr.width != w || exr.height != h)
    throw Error("--reference is " + std::to_string(exr.width) + "x" + std::to_string(exr.height) +
                ", the graph renders " + std::to_string(w) + "x" + std::to_string(h));
  std::vector<std::string> names = {s.port, s.node, s.node + "_" + s.port};
  if (mainImage) names.insert(names.begin(), "");
  for (const auto& n : names) {
    const std::string p = n.empty() ? "" : n + ".";
    int c[4] = {exr.channelIndex(p + "R"), exr.channelIndex(p + "G"), exr.channelIndex(p + "B"),
                exr.channelIndex(p + "A")};
    if (c[0] < 0) c[0] = c[1] = c[2] = exr.channelIndex(p + "Y");
    if (c[0] < 0 || c[1] < 0 || c[2] < 0) continue;
    std::vector<float> out(size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < 4; ++k)
          out[(size_t(y) * w + x) * 4 + k] = k == 3 && c[3] < 0 ? 1.0f : exr.at(x, y, c[k]);
    return out;
  }
  throw Error("--reference has no layer for '" + s.node + "." + s.port + "' (looked for " +
              names.back() + ", " + s.port + ", " + s.node + ")");
}

}  // namespace

int runTradeoff(const Graph& graph, GpuSession& session, const TradeoffOptions& o) {
  const Registry& reg = builtinRegistry();
  Diagnostics diags;
  const CompiledGraph compiled = compileGraph(graph, reg, diags);
  const Graph g = withoutOutputs(graph);

  std::vector<Subject> subjects;
  std::vector<std::string> stochastic;
  std::string shownComposite;
  for (const auto& cn : compiled.order) {
    const NodeSpec& n = graph.nodes[cn.node];
    if (cn.decl->stochastic && !cn.decl->sampleParams.empty()) {
      stochastic.push_back(n.id);
      if (!o.only.empty() && o.only != n.id) continue;
      // Every image layer of the pass; with --samplers, every estimator × random source of a
      // pass that offers them.
      // With --samplers: every estimator × random source a pass offers.
      std::vector<std::vector<std::pair<std::string, std::string>>> variants{{}};
      if (o.samplers)
        for (const char* knob : {"sampler", "random"})
          if (const ParamDecl* pd = cn.decl->param(knob)) {
            std::vector<std::vector<std::pair<std::string, std::string>>> next;
            for (const auto& v : variants)
              for (const auto& choice : pd->choices) {
                auto w = v;
                w.push_back({knob, choice});
                next.push_back(w);
              }
            variants = next;
          }
      // With --light-cache, a pass that can read one (and does not already) gets a twin of
      // each curve that does.
      const InputDecl* cacheIn = cn.decl->input("light_cache");
      const InputSpec* linked = n.input("light_cache");
      const bool twin = o.lightCache && cacheIn && !(linked && !linked->links.empty());
      for (const auto& out : cn.decl->outputs) {
        if (out.type != PortType::Color && out.type != PortType::Scalar) continue;
        for (const auto& v : variants) {
          std::string label;
          for (const auto& [k, c] : v) label += (label.empty() ? "" : "/") + c;
          subjects.push_back({n.id, out.name, {n.id}, false, v, label, "", ""});
          if (twin)
            subjects.push_back({n.id,
                                out.name,
                                {n.id},
                                false,
                                v,
                                label + (label.empty() ? "" : "/") + "light cache",
                                lightCacheId(n.id),
                                ""});
          // --denoised: the same layer through a Denoise guided by the pass's own hit bundle.
          if (const InputSpec* hit = n.input("hit"); o.denoised && hit && !hit->links.empty())
            subjects.push_back({n.id,
                                out.name,
                                {n.id},
                                false,
                                v,
                                label + (label.empty() ? "" : ", ") + "denoised",
                                "",
                                hit->links.front().from.text()});
        }
      }
    }
    if (cn.decl->category == NodeCategory::Output && shownComposite.empty())
      for (const auto& in : n.inputs)
        if (in.name == "image" && !in.links.empty()) shownComposite = in.links.front().from.node;
  }
  if (subjects.empty()) {
    std::cerr << "bench --tradeoff: " << graph.file
              << " has no stochastic pass with sample counts: nothing to trade\n";
    return 1;
  }
  if (!o.only.empty() && subjects.empty()) {
    std::cerr << "bench --tradeoff: --only " << o.only
              << " is not a stochastic pass the graph's outputs use\n";
    return 1;
  }
  if (const NodeSpec* c = graph.find(shownComposite); c && c->type == "Composite" && o.only.empty())
    subjects.push_back({c->id, "image", stochastic, true, {}, "", "", ""});

  io::Image refFile;
  if (!o.reference.empty()) refFile = io::readImage(o.reference);

  std::vector<int> counts;
  for (int c = 1; c <= o.maxCount; c *= 2) counts.push_back(c);
  const int refCount = o.referenceCount > 0 ? o.referenceCount : 4 * o.maxCount;
  const int total = int(subjects.size() * counts.size()) * o.seeds;
  int done = 0;
  const bool tty = isatty(fileno(stderr));
  std::vector<Row> rows;
  Executor ex(session.gpu(), reg);
  BuildTimes builds;
  try {
    for (const auto& s : subjects) {
      const std::string name =
          s.composite ? s.node + " (all passes)"
                      : s.node + "." + s.port + (s.variant.empty() ? "" : " [" + s.variant + "]");
      {  // untimed: shader compiles, each seed's random vectors, first-use allocations
        Graph warm = g;
        applySets(warm, s);
        setCounts(warm, reg, s.passes, 1);
        double ms = 0;
        for (int k = 0; k < o.seeds; ++k) render(ex, warm, s, uint32_t(1 + k), 1, ms, builds);
      }
      std::vector<float> ref;
      if (!o.reference.empty()) {
        // The warm-up just rendered the subject: its output gives the size.
        const auto [node, port] = measured(s);
        auto tex = std::dynamic_pointer_cast<const ImageResource>(ex.output(node, port));
        ref = referenceFromFile(refFile, s, s.composite, tex->width(), tex->height());
      } else {
        // The traced estimator, without the subject's light cache: the reference is what the
        // cache approximates.
        Graph refGraph = g;
        setCounts(refGraph, reg, s.passes, refCount);
        // Samplers are all measured against an unbiased one, so the paper's bias shows:
        // importance sampling where the pass offers it, independent random numbers always.
        Subject layer = s;  // the traced layer itself, converged: no cache, no filter
        layer.denoiseHit.clear();
        layer.cache.clear();
        if (!s.sets.empty()) {
          Subject unbiased = layer;
          for (auto& [knob, value] : unbiased.sets)
            value = knob == "sampler" ? "importance" : "independent";
          applySets(refGraph, unbiased);
        }
        std::fprintf(stderr, "%s%-32s reference: %d samples x %d passes%s", tty ? "\r" : "",
                     name.c_str(), refCount, o.referencePasses, tty ? " ..." : "\n");
        double ms = 0;
        ref = render(ex, refGraph, layer, 9973, o.referencePasses, ms, builds);
      }
      std::vector<char> hit(ref.size() / 4);
      size_t hits = 0;
      for (size_t i = 0; i < hit.size(); ++i) hits += (hit[i] = ref[i * 4 + 3] > 0);
      if (hits == 0) throw Error("'" + name + "' covers no pixel in the reference");

      for (int c : counts) {
        Graph gc = g;
        applySets(gc, s);
        setCounts(gc, reg, s.passes, c);
        std::vector<double> sum(ref.size(), 0), sumSq(ref.size(), 0), mse, rel, times;
        for (int k = 0; k < o.seeds; ++k) {
          ++done;
          if (tty || k + 1 == o.seeds)
            std::fprintf(stderr, "%s%-32s count %5d, seed %d/%d  [%d/%d]%s", tty ? "\r" : "",
                         name.c_str(), c, k + 1, o.seeds, done, total, tty ? "   " : "\n");
          double ms = 0;
          const auto img = render(ex, gc, s, uint32_t(1 + k), 1, ms, builds);
          times.push_back(ms);
          double e = 0, r = 0;
          for (size_t i = 0; i < hit.size(); ++i) {
            if (!hit[i]) continue;
            for (int ch = 0; ch < 3; ++ch) {
              const double x = img[i * 4 + ch], y = ref[i * 4 + ch];
              e += (x - y) * (x - y);
              r += (x - y) * (x - y) / (y * y + 1e-2);
              sum[i * 4 + ch] += x;
              sumSq[i * 4 + ch] += x * x;
            }
          }
          mse.push_back(e / (3.0 * hits));
          rel.push_back(r / (3.0 * hits));
        }
        // Per pixel: the mean over seeds against the reference (bias) and the spread of the
        // seeds around their mean (variance); bias² is corrected for the mean's own variance.
        double bias2 = 0, var = 0;
        const int n = o.seeds;
        for (size_t i = 0; i < hit.size(); ++i) {
          if (!hit[i]) continue;
          for (int ch = 0; ch < 3; ++ch) {
            const double m = sum[i * 4 + ch] / n;
            const double v = n > 1 ? (sumSq[i * 4 + ch] - n * m * m) / (n - 1) : 0;
            const double d = m - ref[i * 4 + ch];
            bias2 += d * d - (n > 1 ? v / n : 0);
            var += std::max(v, 0.0);
          }
        }
        bias2 /= 3.0 * hits;
        var /= 3.0 * hits;
        double meanMse = 0, meanRel = 0;
        for (size_t k = 0; k < mse.size(); ++k) meanMse += mse[k] / n, meanRel += rel[k] / n;
        rows.push_back({name, c, median(times), std::sqrt(meanMse), meanRel,
                        std::sqrt(std::max(bias2, 0.0)), std::sqrt(var)});
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\n");
    std::cerr << "bench --tradeoff: " << e.what() << "\n";
    return 1;
  }
  if (tty) std::fprintf(stderr, "\n");

  std::error_code ec;
  std::filesystem::create_directories(o.outDir, ec);
  std::string csv = "subject,samples,gpu_ms,rmse,rel_mse,bias,stddev\n";
  std::string md =
      "| subject | samples | GPU ms | RMSE | rel. MSE | bias | std. dev. |\n"
      "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  char buf[256];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%s,%d,%.4f,%.6g,%.6g,%.6g,%.6g\n", r.subject.c_str(), r.count,
                  r.gpuMs, r.rmse, r.relMse, r.bias, r.stddev);
    csv += buf;
    std::snprintf(buf, sizeof buf, "| %s | %d | %.2f | %.4g | %.3g | %.3g | %.3g |\n",
                  r.subject.c_str(), r.count, r.gpuMs, r.rmse, r.relMse, r.bias, r.stddev);
    md += buf;
  }
  const std::string header =
      graph.file + " on " + session.gpu().info().renderer + ": " + std::to_string(o.seeds) +
      " seeds per count; error over the " + "reference's covered pixels; " +
      (o.reference.empty() ? "reference rendered at " + std::to_string(refCount) + " samples x " +
                                 std::to_string(o.referencePasses) + " passes"
                           : "reference " + o.reference) +
      "\n\n";
  const std::string dir = o.outDir;
  writeTextAtomically(dir + "/tradeoff.csv", csv);
  writeTextAtomically(dir + "/tradeoff.md", header + md);
  std::printf("%s%s", header.c_str(), md.c_str());

  // The plot: gnuplot (Debian's gnuplot-nox), error against time, log–log, a curve per subject.
  std::string gp =
      "set terminal pngcairo size 1400,800 font ',10'\nset output '" + dir +
      "/tradeoff.png.tmp'\nset datafile separator ','\nset logscale xy\n"
      "set xlabel 'GPU time per accumulation pass (ms)'\nset ylabel 'RMSE against the reference'\n"
      "set key outside right Left reverse font ',9'\nset grid\nset title '" +
      graph.name + ": error against time'\nplot ";
  std::vector<std::string> names;
  for (const auto& r : rows)
    if (std::find(names.begin(), names.end(), r.subject) == names.end()) names.push_back(r.subject);
  for (size_t i = 0; i < names.size(); ++i)
    gp += std::string(i ? ", " : "") + "'" + dir + "/tradeoff.csv' using (strcol(1) eq '" +
          names[i] + "' ? $3 : 1/0):4 with linespoints title '" + names[i] + "'";
  gp += "\n";
  writeTextAtomically(dir + "/tradeoff.gp", gp);
  const std::string cmd = "gnuplot '" + dir + "/tradeoff.gp' 2>&1";
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::cerr << "bench --tradeoff: gnuplot is not installed (apt-get install gnuplot-nox; "
                 "scripts/setup.sh does): "
              << dir << "/tradeoff.png not drawn\n";
    return 1;
  }
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "bench --tradeoff: gnuplot failed on " << dir << "/tradeoff.gp\n";
    return 1;
  }
  std::filesystem::rename(dir + "/tradeoff.png.tmp", dir + "/tradeoff.png", ec);
  std::printf("\nwrote %s/tradeoff.csv, tradeoff.md, tradeoff.png\n", dir.c_str());
  return 0;
}

}  // namespace strata::app
