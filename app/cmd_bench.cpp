// strata bench GRAPH : per-node GPU time, median of several runs after a warm-up. Every run
// re-executes every node (a fresh executor), so caching never hides work.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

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
  cmd->add_option("--warmup", o->warmup, "untimed runs first (default 1)")->check(CLI::Range(0, 100));
  cmd->add_option("--size", o->size, "image size WxH for every Camera");
  cmd->add_option("--set", o->sets, "override a parameter: node.param=value");
  cmd->callback([o, &exitCode] {
    auto g = loadForRun(o->graph, {o->sets, o->size});
    if (!g) {
      exitCode = 1;
      return;
    }
    // Files are not what is measured: benchmark the graph minus its Output nodes' writes by
    // timing every node but reporting passes; outputs still run (read-back is real work).
    auto session = GpuSession::open();
    if (!session) {
      exitCode = 2;
      return;
    }
    std::map<std::string, std::vector<double>> gpu;
    std::vector<std::string> order;
    try {
      Executor exec(session->gpu(), builtinRegistry());
      for (int i = 0; i < o->warmup + o->runs; ++i) {
        // A new seed each run forces stochastic passes to re-run; resources are re-made too.
        Executor fresh(session->gpu(), builtinRegistry());
        fresh.setGraph(*g);
        RunSettings rs;
        rs.seed = 1000 + i;
        rs.graphDir = g->directory();
        rs.outputDir = "/tmp";
        rs.graphName = g->name;
        const RunReport r = fresh.run(rs);
        if (i < o->warmup) continue;
        for (const auto& n : r.nodes) {
          if (!gpu.count(n.id)) order.push_back(n.id);
          gpu[n.id].push_back(n.gpuMs);
        }
      }
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      exitCode = 1;
      return;
    }
    std::printf("device: %s (%s)\n", session->info().renderer.c_str(), session->info().platform.c_str());
    std::printf("%-16s %12s %12s %12s\n", "node", "median ms", "min ms", "max ms");
    double total = 0;
    for (const auto& id : order) {
      auto v = gpu[id];
      std::sort(v.begin(), v.end());
      const double med = v[v.size() / 2];
      total += med;
      std::printf("%-16s %12.2f %12.2f %12.2f\n", id.c_str(), med, v.front(), v.back());
    }
    std::printf("%-16s %12.2f\n", "total", total);
  });
}

}  // namespace strata::app
