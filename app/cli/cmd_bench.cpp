// strata bench GRAPH : per-node GPU time, median of several runs after a warm-up. Every run
// re-executes every node (a fresh executor), so caching never hides work.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include "cli/commands.h"
#include "cli/session.h"
#include "graph/compiler.h"
#include "graph/param_view.h"
#include "measure/denoise_target.h"
#include "measure/tradeoff.h"
#include "measure/work_scaling.h"
#include "nodes.h"

namespace strata::app {

namespace {

// One executor along a camera path, as an interactive viewer would run: resources stay cached,
// everything the camera reaches re-runs each frame. A frame ends when the GPU is done
// (glFinish), like VTK's Render + WaitForCompletion.
int benchCameraPath(Graph g, GpuSession& session, const std::string& file, double stepDeg,
                    int frames) {
  const Registry& reg = builtinRegistry();
  Executor ex(session.gpu(), reg);
  std::vector<double> wall, gpuTotal;
  std::map<std::string, std::vector<double>> perNode;
  std::vector<std::string> order;
  try {
    for (int f = 0; f <= frames; ++f) {  // frame 0 warms up: loading, shader compiles
      if (f > 0)
        for (auto& n : g.nodes)
          if (n.type == "Camera") {
            const ParamView p(reg.find("Camera")->params, n.params);
            n.setParam("azimuth", p.number("azimuth") + stepDeg);
          }
      ex.setGraph(g);
      RunSettings rs = runSettingsFor(g, 1, "");
      rs.writeOutputs = false;
      glFinish();
      const auto t0 = std::chrono::steady_clock::now();
      const RunReport r = ex.run(rs);
      glFinish();
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\r%s %d/%d", f == 0 ? "warm-up" : "frame", f, frames);
      if (f == 0) continue;
      wall.push_back(ms);
      double sum = 0;
      for (const auto& n : r.nodes) {
        if (!n.executed) continue;
        if (!perNode.count(n.id)) order.push_back(n.id);
        perNode[n.id].push_back(n.gpuMs);
        sum += n.gpuMs;
      }
      gpuTotal.push_back(sum);
    }
    std::fprintf(stderr, "\n");
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  std::printf("%s on %s (%s): camera path of %d frames, %g° apart\n\n", file.c_str(),
              session.info().renderer.c_str(), session.info().platform.c_str(), frames, stepDeg);
  std::printf("| node | median GPU ms |\n| --- | ---: |\n");
  for (const auto& id : order) std::printf("| %s | %.1f |\n", id.c_str(), median(perNode[id]));
  std::printf("\nframe: median %.1f ms wall (min %.1f, max %.1f), %.1f ms GPU\n", median(wall),
              *std::min_element(wall.begin(), wall.end()),
              *std::max_element(wall.begin(), wall.end()), median(gpuTotal));
  std::printf(
      "RESULT {\"graph\": \"%s\", \"frames\": %d, \"median_ms\": %.2f, "
      "\"gpu_ms\": %.2f}\n",
      file.c_str(), frames, median(wall), median(gpuTotal));
  return 0;
}

// Each node with a skip_empty switch, alone with what feeds it, on against off: the samples
// per ray and the GPU time empty-space skipping saves.
void benchSkipping(const Graph& g, GpuSession& session, const std::vector<std::string>& order,
                   const std::map<std::string, std::string>& types, int runs, int warmup) {
  const Registry& reg = builtinRegistry();
  bool header = false;
  for (const auto& id : order) {
    const ParamDecl* skip = reg.find(types.at(id))->param("skip_empty");
    if (!skip || skip->type != ParamType::Bool) continue;
    double ms[2] = {0, 0};
    int64_t perRay[2] = {0, 0};
    for (int on = 0; on < 2; ++on) {
      Graph c = withoutOutputs(g);
      c.find(id)->setParam("skip_empty", on == 1);
      CompileOptions opts;
      opts.roots = {id};
      opts.requireOutput = false;
      std::vector<double> t;
      for (int i = 0; i < warmup + runs; ++i) {
        Executor fresh(session.gpu(), reg);
        fresh.setGraph(c, opts);
        RunSettings rs = runSettingsFor(c, 1000 + i, "");
        rs.writeOutputs = false;
        const RunReport r = fresh.run(rs);
        if (i < warmup) continue;
        for (const auto& n : r.nodes)
          if (n.id == id) t.push_back(n.gpuMs);
        if (const auto it = r.samples.find(id + ".volume_samples_per_ray"); it != r.samples.end())
          perRay[on] = it->second;
      }
      ms[on] = median(t);
    }
    if (!header) {
      std::printf(
          "\nEmpty-space skipping, each node alone with what feeds it, median GPU ms of %d "
          "runs:\n\n"
          "| node | samples per ray, skipping | without | ms, skipping | without | saved |\n"
          "| --- | ---: | ---: | ---: | ---: | ---: |\n",
          runs);
      header = true;
    }
    std::printf("| %s | %lld | %lld | %.1f | %.1f | %.1f ms (%.0f%%) |\n", id.c_str(),
                (long long)perRay[1], (long long)perRay[0], ms[1], ms[0], ms[0] - ms[1],
                ms[0] > 0 ? 100.0 * (ms[0] - ms[1]) / ms[0] : 0.0);
  }
}

}  // namespace

void addBenchCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string graph, size;
    std::vector<std::string> sets;
    int runs = 5, warmup = 1;
    double orbit = 0;
    int frames = 10;
    bool tradeoff = false, scaling = false;
    TradeoffOptions t;
    ScalingOptions s;
    std::string against;
    DenoiseTargetOptions d;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = cli.add_subcommand("bench", "Per-node GPU time (timer queries), median of runs");
  cmd->add_option("graph", o->graph, "graph file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--runs", o->runs, "timed runs (default 5)")->check(CLI::Range(1, 1000));
  cmd->add_option("--warmup", o->warmup, "untimed runs first (default 1)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--size", o->size, "image size WxH for every Camera");
  cmd->add_option("--set", o->sets, "override a parameter: node.param=value");
  cmd->add_option("--orbit", o->orbit,
                  "camera path: turn every Camera by DEG degrees before each timed frame and "
                  "time whole frames (what an interactive user waits for)");
  cmd->add_option("--frames", o->frames, "timed frames of the camera path (default 10)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--scaling", o->scaling,
                "each stochastic pass's GPU time as its sample count doubles from 16 to "
                "--scaling-max (full work: the time doubles; a pass cut short stays flat)");
  cmd->add_option("--scaling-max", o->s.maxCount, "scaling: the largest count (default 4096)")
      ->check(CLI::Range(16, 1 << 16));
  cmd->add_flag("--tradeoff", o->tradeoff,
                "sweep each stochastic pass's sample counts (1, 2, 4, ...) and the composite's: "
                "GPU time against error from a converged reference (CSV, table, plot)");
  cmd->add_option("--reference", o->t.reference,
                  "tradeoff: an EXR of the graph to measure against (default: rendered by the "
                  "bench at 4x the largest count, 8 accumulation passes)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--samplers", o->t.samplers,
                "tradeoff: a curve per estimator x random source of each pass, all against an "
                "unbiased reference (importance sampling, independent random numbers)");
  cmd->add_option("--only", o->t.only, "tradeoff, scaling: sweep only this pass (node id)");
  cmd->add_flag("--light-cache", o->t.lightCache,
                "tradeoff: beside each curve of a pass that can read a LightCache, the same "
                "reading its way out from one (built from the pass's inputs; its build time "
                "counted in every point)");
  cmd->add_flag("--denoised", o->t.denoised,
                "tradeoff: beside each layer, the same layer through a Denoise (default "
                "settings), measured against the converged layer: bias is what the filter takes "
                "away, std. dev. the noise it leaves");
  cmd->add_option("--max-count", o->t.maxCount, "tradeoff: largest sample count (default 64)")
      ->check(CLI::Range(1, 1 << 16));
  cmd->add_option("--seeds", o->t.seeds, "tradeoff: estimates per count (default 4)")
      ->check(CLI::Range(2, 256));
  cmd->add_option("-o,--output", o->t.outDir,
                  "tradeoff: folder for the CSV, table and plot "
                  "(default out/tradeoff/GRAPH_NAME)");
  cmd->add_option("--against", o->against,
                  "denoise target: GRAPH (one accumulation pass) against this undenoised graph "
                  "after --baseline-passes, side by side: composite RMSE and GPU time over "
                  "--seeds, against the baseline after --reference-passes (or --reference)")
      ->check(CLI::ExistingFile);
  // Accumulation passes were called frames before shots; --frames above is the camera path's.
  const RenamedOption baselinePasses =
      addRenamedOption(cmd, "--baseline-passes", "--baseline-frames", o->d.baselinePasses,
                       "denoise target: accumulation passes of the baseline (default 32)",
                       "the baseline's progressive accumulation passes")
          .check(CLI::Range(1, 100000));
  const RenamedOption referencePasses =
      addRenamedOption(cmd, "--reference-passes", "--reference-frames", o->d.referencePasses,
                       "denoise target: accumulation passes of the reference render (default 256)",
                       "the reference's progressive accumulation passes")
          .check(CLI::Range(1, 1000000));
  cmd->callback([o, baselinePasses, referencePasses, &exitCode] {
    if (const std::string bad = checkRenamed({baselinePasses, referencePasses}); !bad.empty()) {
      std::cerr << "strata bench: " << bad << "\n";
      exitCode = 1;
      return;
    }
    auto g = loadForRun(o->graph, {o->sets, o->size});
    if (!g) {
      exitCode = 1;
      return;
    }
    auto session = GpuSession::open();
    if (!session) {
      exitCode = 2;
      return;
    }
    if (o->scaling) {
      o->s.only = o->t.only;
      o->s.runs = o->runs;
      exitCode = runScaling(*g, *session, o->s);
      return;
    }
    if (o->tradeoff) {
      if (o->t.outDir.empty()) o->t.outDir = "out/tradeoff/" + g->name;
      exitCode = runTradeoff(*g, *session, o->t);
      return;
    }
    if (!o->against.empty()) {
      auto base = loadForRun(o->against, {{}, o->size});  // --set is for GRAPH alone
      if (!base) {
        exitCode = 1;
        return;
      }
      o->d.reference = o->t.reference;
      o->d.seeds = o->t.seeds;
      o->d.outDir = o->t.outDir.empty() ? "out/denoise/" + g->name : o->t.outDir;
      exitCode = runDenoiseTarget(*g, *base, *session, o->d);
      return;
    }
    if (o->orbit != 0) {
      exitCode = benchCameraPath(*g, *session, o->graph, o->orbit, o->frames);
      return;
    }
    std::map<std::string, std::vector<double>> gpu;
    std::map<std::string, std::string> types;
    std::map<std::string, int64_t> samples;
    std::vector<std::string> order;
    try {
      for (int i = 0; i < o->warmup + o->runs; ++i) {
        // A fresh executor each run: nothing is cached, every node does its work. Output nodes
        // are left out: file writing is not what is measured.
        Executor fresh(session->gpu(), builtinRegistry());
        fresh.setGraph(*g);
        RunSettings rs = runSettingsFor(*g, 1000 + i, "");
        rs.writeOutputs = false;
        const RunReport r = fresh.run(rs);
        samples = r.samples;
        std::fprintf(stderr, "\r%s run %d/%d", i < o->warmup ? "warm-up" : "timed",
                     i < o->warmup ? i + 1 : i + 1 - o->warmup,
                     i < o->warmup ? o->warmup : o->runs);
        if (i < o->warmup) continue;
        for (const auto& n : r.nodes) {
          if (!gpu.count(n.id)) order.push_back(n.id);
          gpu[n.id].push_back(n.gpuMs);
          types[n.id] = n.type;
        }
      }
      std::fprintf(stderr, "\n");
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      exitCode = 1;
      return;
    }
    const Registry& reg = builtinRegistry();
    std::printf("%s on %s (%s), %d runs after %d warm-up, median GPU ms per node\n\n",
                o->graph.c_str(), session->info().renderer.c_str(),
                session->info().platform.c_str(), o->runs, o->warmup);
    std::printf(
        "| node | type | samples | median ms | min ms | max ms |\n| --- | --- | --- | ---: | ---: "
        "| ---: |\n");
    double passes = 0, all = 0;
    for (const auto& id : order) {
      auto v = gpu[id];
      std::sort(v.begin(), v.end());
      const double med = v[v.size() / 2];
      all += med;
      const bool pass = reg.find(types[id])->category == NodeCategory::Pass;
      if (pass) passes += med;
      std::string s;
      for (const auto& [k, n] : samples)
        // The accumulation count is not a sample count (`frames` is its old name).
        if (k.rfind(id + ".", 0) == 0 && k.find(".frames") == std::string::npos &&
            k.find(".passes") == std::string::npos)
          s += (s.empty() ? "" : ", ") + k.substr(id.size() + 1) + " " + std::to_string(n);
      std::printf("| %s | %s | %s | %.1f | %.1f | %.1f |\n", id.c_str(), types[id].c_str(),
                  s.c_str(), med, v.front(), v.back());
    }
    std::printf("| **passes** | FirstHit … Composite | | **%.1f** | | |\n", passes);
    std::printf("| all | with loading the resources | | %.1f | | |\n", all);
    try {
      benchSkipping(*g, *session, order, types, o->runs, o->warmup);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      exitCode = 1;
    }
  });
}

}  // namespace strata::app
