#include "measure/denoise_target.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "base/atomic_file.h"
#include "exec/executor.h"
#include "graph/compiler.h"
#include "graph/param_view.h"
#include "io/image_io.h"
#include "nodes.h"

namespace strata::app {

namespace {

using Pixels = std::vector<float>;  // RGBA, row 0 first
using Images = std::map<std::string, Pixels>;

// "node.port" with the port spelled out (a bare `node` link means its first output).
std::string fullName(const Graph& g, const LinkRef& l) {
  if (!l.port.empty()) return l.node + "." + l.port;
  const NodeSpec* n = g.find(l.node);
  const NodeDecl* d = n ? builtinRegistry().find(n->type) : nullptr;
  return l.node + "." + (d && !d->outputs.empty() ? d->outputs.front().name : "");
}

std::pair<std::string, std::string> split(const std::string& s) {
  const size_t dot = s.find('.');
  return {s.substr(0, dot), s.substr(dot + 1)};
}

// The node the graph's first Output shows, and that Output's PNG exposure.
std::string shownImage(const Graph& g, double* exposure = nullptr) {
  for (const auto& n : g.nodes) {
    const NodeDecl* d = builtinRegistry().find(n.type);
    if (!d || d->category != NodeCategory::Output) continue;
    if (const InputSpec* in = n.input("image"); in && !in->links.empty()) {
      if (exposure) *exposure = ParamView(d->params, n.params).number("exposure");
      return fullName(g, in->links.front().from);
    }
  }
  throw Error(g.file + ": no Output shows an image: nothing to measure");
}

struct Run {
  std::map<int, Images> at;  // after that many accumulation passes
  double gpuMs = 0;  // passes only; deterministic ones once, stochastic ones per accumulation
  std::vector<std::pair<std::string, double>> perNode;  // the same, per pass, in run order
};

// Renders `g` with a fresh executor (nothing cached, every pass does its work) for `passes`
// accumulation passes, reading `probes` after each count in `snapshots` and after the last.
// Passes named in `untimed` are left out of the time.
Run render(GpuSession& session, const Graph& g, const std::vector<std::string>& probes,
           uint32_t seed, int passes, const std::vector<int>& snapshots,
           const std::vector<std::string>& untimed = {}) {
  const Registry& reg = builtinRegistry();
  CompileOptions opts;
  opts.requireOutput = false;
  for (const auto& p : probes) opts.roots.push_back(split(p).first);
  Executor ex(session.gpu(), reg);
  ex.setGraph(g, opts);
  RunSettings rs = runSettingsFor(g, seed, "");
  rs.writeOutputs = false;
  Run out;
  std::map<std::string, bool> timedOnce;
  for (int f = 0; f < passes; ++f) {
    rs.frame = f;
    const RunReport r = ex.run(rs);
    for (const auto& t : r.nodes) {
      const NodeDecl* d = reg.find(t.type);
      if (!t.executed || d->category != NodeCategory::Pass ||
          std::find(untimed.begin(), untimed.end(), t.id) != untimed.end())
        continue;
      if (d->stochastic || !timedOnce[t.id]) {
        out.gpuMs += t.gpuMs;
        auto it = std::find_if(out.perNode.begin(), out.perNode.end(),
                               [&](const auto& p) { return p.first == t.id; });
        if (it == out.perNode.end())
          out.perNode.push_back({t.id, t.gpuMs});
        else
          it->second += t.gpuMs;
      }
      timedOnce[t.id] = true;
    }
    const bool snap =
        f + 1 == passes || std::find(snapshots.begin(), snapshots.end(), f + 1) != snapshots.end();
    if (!snap) continue;
    for (const auto& p : probes) {
      const auto [node, port] = split(p);
      auto img = std::dynamic_pointer_cast<const ImageResource>(ex.output(node, port));
      if (!img) throw Error("'" + p + "' gave no image");
      out.at[f + 1][p] = img->texture->readRgba();
    }
  }
  return out;
}

// RMSE over rgb, all pixels or only where the reference is covered (alpha > 0).
double rmse(const Pixels& a, const Pixels& ref, bool coveredOnly) {
  double e = 0;
  size_t n = 0;
  for (size_t i = 0; i + 3 < ref.size(); i += 4) {
    if (coveredOnly && ref[i + 3] <= 0) continue;
    for (int c = 0; c < 3; ++c)
      e += (double(a[i + c]) - ref[i + c]) * (double(a[i + c]) - ref[i + c]);
    n += 3;
  }
  return n ? std::sqrt(e / double(n)) : 0;
}

// Over seeds: bias (the mean over seeds against the reference, corrected for the mean's own
// variance) and standard deviation (the seeds' spread), RMS over the covered pixels.
std::pair<double, double> biasAndStddev(const std::vector<Pixels>& runs, const Pixels& ref) {
  const size_t k = runs.size();
  double bias2 = 0, var = 0;
  size_t n = 0;
  for (size_t i = 0; i + 3 < ref.size(); i += 4) {
    if (ref[i + 3] <= 0) continue;
    for (int c = 0; c < 3; ++c) {
      double s = 0, s2 = 0;
      for (const auto& r : runs) s += r[i + c], s2 += double(r[i + c]) * r[i + c];
      const double m = s / double(k);
      const double v = k > 1 ? std::max(0.0, (s2 - double(k) * m * m) / double(k - 1)) : 0;
      bias2 += (m - ref[i + c]) * (m - ref[i + c]) - (k > 1 ? v / double(k) : 0);
      var += v;
      ++n;
    }
  }
  return {std::sqrt(std::max(0.0, bias2 / double(n))), std::sqrt(var / double(n))};
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}
double spread(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

float srgb(float linear) {
  const float x = std::isfinite(linear) ? std::clamp(linear, 0.0f, 1.0f) : 0.0f;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

}  // namespace

int runDenoiseTarget(const Graph& candidate, const Graph& baseline, GpuSession& session,
                     const DenoiseTargetOptions& o) {
  const Registry& reg = builtinRegistry();
  try {
    double exposure = 0;
    const std::string comp = shownImage(candidate, &exposure);
    const std::string baseComp = shownImage(baseline);
    Graph cand = withoutOutputs(candidate);
    const Graph base = withoutOutputs(baseline);

    // The layers the candidate denoises, and beside its composite a "__noisy" twin whose links
    // skip the Denoise nodes: the same samples (same seed), unfiltered.
    struct Layer {
      std::string denoise, noisy;  // "node.port" in the candidate
      PortType type = PortType::Color;
    };
    std::vector<Layer> layers;
    std::map<std::string, std::string> bypass;  // Denoise node → its layer
    for (const auto& n : cand.nodes)
      if (n.type == "Denoise")
        if (const InputSpec* in = n.input("layer"); in && !in->links.empty()) {
          const std::string src = fullName(cand, in->links.front().from);
          bypass[n.id] = src;
          const auto [sn, sp] = split(src);
          const NodeDecl* sd = reg.find(cand.find(sn)->type);
          layers.push_back({n.id + ".image", src, sd->output(sp)->type});
        }
    if (layers.empty()) throw Error(candidate.file + " has no Denoise node: nothing to measure");
    NodeSpec twin = *cand.find(split(comp).first);
    twin.id = "__noisy";
    for (auto& c : twin.inputRef("layers").links)
      if (const auto it = bypass.find(c.from.node); it != bypass.end()) {
        const auto [sn, sp] = split(it->second);
        c.from.node = sn;
        c.from.port = sp;
      }
    cand.nodes.push_back(twin);

    // The reference: the baseline after many passes (or a reference.exr written before).
    std::vector<std::string> refProbes{baseComp};
    for (const auto& l : layers)
      if (const auto [sn, sp] = split(l.noisy); base.find(sn)) refProbes.push_back(l.noisy);
    Images ref;
    int w = 0, h = 0;
    const std::string refPath = o.outDir + "/reference.exr";
    std::error_code ec;
    std::filesystem::create_directories(o.outDir, ec);
    // Warm-up, untimed: shader compiles, volumes, random textures.
    std::fprintf(stderr, "warm-up\n");
    render(session, cand, {comp}, 1, 1, {});
    render(session, base, {baseComp}, 1, 1, {});
    if (!o.reference.empty()) {
      const io::Image exr = io::readImage(o.reference);
      w = exr.width;
      h = exr.height;
      for (const auto& p : refProbes) {
        const std::string prefix =
            p == baseComp ? "" : split(p).first + "_" + split(p).second + ".";
        const int r = exr.channelIndex(prefix + "R"), a = exr.channelIndex(prefix + "A");
        if (r < 0) continue;
        Pixels px(size_t(w) * h * 4);
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
              px[(size_t(y) * w + x) * 4 + c] =
                  c < 3 ? exr.at(x, y, r + c) : (a >= 0 ? exr.at(x, y, a) : 1.0f);
        ref[p] = px;
      }
      if (!ref.count(baseComp)) throw Error(o.reference + " has no composite (R, G, B, A)");
    } else {
      std::fprintf(stderr, "reference: %s, %d passes\n", baseline.file.c_str(), o.referencePasses);
      Run r = render(session, base, refProbes, 9973, o.referencePasses, {});
      ref = r.at[o.referencePasses];
      const NodeSpec* cam = nullptr;
      for (const auto& n : base.nodes)
        if (n.type == "Camera") cam = &n;
      const ParamView cp(reg.find("Camera")->params, cam->params);
      w = int(cp.integer("width"));
      h = int(cp.integer("height"));
      io::Image exr;
      exr.width = w;
      exr.height = h;
      for (const auto& p : refProbes) {
        const std::string prefix =
            p == baseComp ? "" : split(p).first + "_" + split(p).second + ".";
        for (const char* c : {"R", "G", "B", "A"}) {
          exr.channels.push_back(prefix + c);
          exr.floatChannel.push_back(true);
        }
      }
      exr.pixels.resize(size_t(w) * h * exr.channels.size());
      size_t k = 0;
      for (size_t i = 0; i < size_t(w) * h; ++i)
        for (const auto& p : refProbes)
          for (int c = 0; c < 4; ++c) exr.pixels[k++] = ref[p][i * 4 + c];
      exr.attributes["strata:graph"] = baseline.name;
      exr.attributes["strata:passes"] = std::to_string(o.referencePasses);
      io::writeImage(refPath, exr);
    }

    // Side by side, per seed: the baseline progressively, the candidate for one pass.
    const int F = o.baselinePasses;
    std::vector<int> marks{1};
    if (F > 8) marks.push_back(8);
    std::map<int, std::vector<double>> baseErr, baseMs;
    std::vector<double> candErr, noisyErr, candMs;
    std::map<std::string, std::map<std::string, std::vector<double>>> layerErr;
    std::map<std::string, std::vector<Pixels>> denoisedRuns, noisyRuns;
    std::vector<std::pair<std::string, std::vector<double>>> baseNodes, candNodes;
    auto collect = [](std::vector<std::pair<std::string, std::vector<double>>>& into,
                      const Run& r) {
      for (const auto& [id, ms] : r.perNode) {
        auto it =
            std::find_if(into.begin(), into.end(), [&](const auto& p) { return p.first == id; });
        if (it == into.end())
          into.push_back({id, {ms}});
        else
          it->second.push_back(ms);
      }
    };
    Images firstSeed;
    std::vector<std::string> baseProbes = refProbes;
    std::vector<std::string> candProbes{comp, "__noisy.image"};
    for (const auto& l : layers) {
      candProbes.push_back(l.denoise);
      candProbes.push_back(l.noisy);
    }
    for (int s = 0; s < o.seeds; ++s) {
      const uint32_t seed = uint32_t(1 + s);
      std::fprintf(stderr, "seed %d/%d: %s, %d passes\n", s + 1, o.seeds, baseline.file.c_str(), F);
      Run b = render(session, base, baseProbes, seed, F, marks);
      for (int m : marks) baseErr[m].push_back(rmse(b.at[m][baseComp], ref[baseComp], false));
      baseErr[F].push_back(rmse(b.at[F][baseComp], ref[baseComp], false));
      baseMs[F].push_back(b.gpuMs);
      collect(baseNodes, b);
      std::fprintf(stderr, "seed %d/%d: %s, 1 pass\n", s + 1, o.seeds, candidate.file.c_str());
      Run c = render(session, cand, candProbes, seed, 1, {}, {"__noisy"});
      Images& ci = c.at[1];
      candErr.push_back(rmse(ci[comp], ref[baseComp], false));
      noisyErr.push_back(rmse(ci["__noisy.image"], ref[baseComp], false));
      candMs.push_back(c.gpuMs);
      collect(candNodes, c);
      for (const auto& l : layers) {
        if (!ref.count(l.noisy)) continue;
        const Pixels& r = ref[l.noisy];
        layerErr[l.noisy]["base1"].push_back(rmse(b.at[1][l.noisy], r, true));
        layerErr[l.noisy]["baseF"].push_back(rmse(b.at[F][l.noisy], r, true));
        layerErr[l.noisy]["noisy"].push_back(rmse(ci[l.noisy], r, true));
        layerErr[l.noisy]["denoised"].push_back(rmse(ci[l.denoise], r, true));
        denoisedRuns[l.noisy].push_back(ci[l.denoise]);
        noisyRuns[l.noisy].push_back(ci[l.noisy]);
      }
      if (s == 0) {
        firstSeed = ci;
        firstSeed["base." + baseComp] = b.at[F][baseComp];
        for (const auto& l : layers)
          if (b.at[F].count(l.noisy)) firstSeed["base." + l.noisy] = b.at[F][l.noisy];
      }
    }

    const double tF = median(baseMs[F]), tD = median(candMs);
    const double eF = mean(baseErr[F]), eD = mean(candErr);
    const bool metError = eD <= eF, metTime = tD <= tF / 16.0;
    char buf[512];
    std::string md =
        candidate.file + " (1 pass) against " + baseline.file + " on " +
        session.gpu().info().renderer + ", " + std::to_string(w) + "x" + std::to_string(h) + ", " +
        std::to_string(o.seeds) + " seeds; reference: " +
        (o.reference.empty()
             ? baseline.file + " at " + std::to_string(o.referencePasses) + " passes"
             : o.reference) +
        ". Composite RMSE in linear HDR over all pixels (mean ± sd over seeds); GPU "
        "ms of every pass, median over seeds (deterministic passes once, stochastic "
        "ones per accumulation pass).\n\n"
        "| render | passes | GPU ms | composite RMSE |\n| --- | ---: | ---: | ---: |\n";
    std::string csv = "render,passes,gpu_ms,rmse,rmse_sd\n";
    auto row = [&](const std::string& name, int passes, double ms, const std::vector<double>& e) {
      std::snprintf(buf, sizeof buf, "| %s | %d | %s | %.4f ± %.4f |\n", name.c_str(), passes,
                    ms > 0 ? (std::to_string(int(std::lround(ms)))).c_str() : "", mean(e),
                    spread(e));
      md += buf;
      std::snprintf(buf, sizeof buf, "%s,%d,%.2f,%.6g,%.6g\n", name.c_str(), passes, ms, mean(e),
                    spread(e));
      csv += buf;
    };
    for (int m : marks) row(baseline.name, m, 0, baseErr[m]);
    row(baseline.name, F, tF, baseErr[F]);
    row(candidate.name + ", layers not denoised", 1, 0, noisyErr);
    row(candidate.name, 1, tD, candErr);
    std::snprintf(buf, sizeof buf,
                  "\nTarget: RMSE %.4f <= %.4f (%s), time %.0f <= %.0f ms = 1/16 of %d passes "
                  "(%s, %.1fx faster).\n",
                  eD, eF, metError ? "met" : "not met", tD, tF / 16.0, F,
                  metTime ? "met" : "not met", tD > 0 ? tF / tD : 0.0);
    md += buf;
    md += "\nGPU ms per pass, median over seeds (" + baseline.name + ": " + std::to_string(F) +
          " accumulation passes, deterministic passes once):\n\n| " + baseline.name +
          " pass | ms | " + candidate.name + " pass | ms |\n| --- | ---: | --- | ---: |\n";
    for (size_t i = 0; i < std::max(baseNodes.size(), candNodes.size()); ++i) {
      auto cell = [&](const std::vector<std::pair<std::string, std::vector<double>>>& v) {
        if (i >= v.size()) return std::string("| | ");
        std::snprintf(buf, sizeof buf, "| %s | %.0f ", v[i].first.c_str(), median(v[i].second));
        return std::string(buf);
      };
      md += cell(baseNodes) + cell(candNodes) + "|\n";
    }
    md +=
        "\nPer denoised layer, RMSE over covered pixels; bias and std. dev. of the denoised "
        "layer over the seeds:\n\n| layer | " +
        baseline.name + " 1 pass | " + baseline.name + " " + std::to_string(F) + " passes | " +
        candidate.name +
        " noisy | denoised | bias | std. dev. | noisy bias |\n"
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const auto& l : layers) {
      if (!layerErr.count(l.noisy)) continue;
      auto& e = layerErr[l.noisy];
      const auto [bias, sd] = biasAndStddev(denoisedRuns[l.noisy], ref[l.noisy]);
      const auto [nbias, nsd] = biasAndStddev(noisyRuns[l.noisy], ref[l.noisy]);
      std::snprintf(buf, sizeof buf,
                    "| %s | %.4f | %.4f | %.4f | **%.4f** | %.4f | %.4f | %.4f |\n",
                    l.noisy.c_str(), mean(e["base1"]), mean(e["baseF"]), mean(e["noisy"]),
                    mean(e["denoised"]), bias, sd, nbias);
      md += buf;
      (void)nsd;
    }
    std::snprintf(buf, sizeof buf,
                  "\nRESULT {\"size\": \"%dx%d\", \"seeds\": %d, \"rmse_denoised\": %.5f, "
                  "\"rmse_baseline\": %.5f, \"baseline_passes\": %d, \"ms_denoised\": %.1f, "
                  "\"ms_baseline\": %.1f, \"met\": %s}\n",
                  w, h, o.seeds, eD, eF, F, tD, tF, metError && metTime ? "true" : "false");
    md += buf;
    writeTextAtomically(o.outDir + "/denoise.md", md);
    writeTextAtomically(o.outDir + "/denoise.csv", csv);
    std::printf("%s", md.c_str());

    // The picture: a row for the composite and one per denoised layer; columns noisy (one
    // pass, not denoised) | denoised | the baseline after F passes | the reference.
    struct Cell {
      const Pixels* px;
      bool colour;
    };
    std::vector<std::vector<Cell>> grid;
    grid.push_back({{&firstSeed["__noisy.image"], true},
                    {&firstSeed[comp], true},
                    {&firstSeed["base." + baseComp], true},
                    {&ref[baseComp], true}});
    for (const auto& l : layers)
      if (ref.count(l.noisy) && firstSeed.count("base." + l.noisy)) {
        const bool colour = l.type == PortType::Color;
        grid.push_back({{&firstSeed[l.noisy], colour},
                        {&firstSeed[l.denoise], colour},
                        {&firstSeed["base." + l.noisy], colour},
                        {&ref[l.noisy], colour}});
      }
    const int gap = 2, cols = 4, rows = int(grid.size());
    io::Image png;
    png.width = cols * w + (cols - 1) * gap;
    png.height = rows * h + (rows - 1) * gap;
    png.channels = {"R", "G", "B", "A"};
    png.pixels.assign(size_t(png.width) * png.height * 4, 1.0f);
    const float scale = std::exp2(float(exposure));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const Cell& cell = grid[r][c];
            const float* s = &(*cell.px)[(size_t(y) * w + x) * 4];
            float* d = &png.pixels[(size_t(r * (h + gap) + y) * png.width + c * (w + gap) + x) * 4];
            for (int k = 0; k < 3; ++k) d[k] = srgb(s[k] * (cell.colour ? scale : 1.0f));
            d[3] = 1;
          }
    io::writeImage(o.outDir + "/denoise.png", png);
    std::printf("\nwrote %s/denoise.md, denoise.csv, denoise.png%s\n", o.outDir.c_str(),
                o.reference.empty() ? ", reference.exr (reuse it with --reference)" : "");
  } catch (const std::exception& e) {
    std::cerr << "bench --against: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace strata::app
