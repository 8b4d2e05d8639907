// strata bench GRAPH : per-node GPU time, median of several runs after a warm-up. Every run
// re-executes every node (a fresh executor), so caching never hides work.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "nodes.h"
#include "session.h"

namespace strata::app {

void addBenchCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string graph, size;
    std::vector<std::string> sets;
    int runs = 5, warmup = 1;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = cli.add_subcommand("bench", "Per-node GPU time (timer queries), median of runs");
  cmd->add_option("graph", o->graph, "graph file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--runs", o->runs, "timed runs (default 5)")->check(CLI::Range(1, 1000));
  cmd->add_option("--warmup", o->warmup, "untimed runs first (default 1)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--size", o->size, "image size WxH for every Camera");
  cmd->add_option("--set", o->sets, "override a parameter: node.param=value");
  cmd->callback([o, &exitCode] {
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
        if (k.rfind(id + ".", 0) == 0 && k.find(".frames") == std::string::npos)
          s += (s.empty() ? "" : ", ") + k.substr(id.size() + 1) + " " + std::to_string(n);
      std::printf("| %s | %s | %s | %.1f | %.1f | %.1f |\n", id.c_str(), types[id].c_str(),
                  s.c_str(), med, v.front(), v.back());
    }
    std::printf("| **passes** | FirstHit … Composite | | **%.1f** | | |\n", passes);
    std::printf("| all | with loading the resources | | %.1f | | |\n", all);
  });
}

}  // namespace strata::app
