// strata reference GRAPH -o DIR : the statistical golden reference of a graph. Renders
// --estimates independent estimates (seeds seed, seed+1, ...; each --passes progressive passes)
// in one executor and writes, for every EXR the graph writes, the per-pixel mean (same name),
// the variance of one estimate (<name>.var.exr) and each estimate's layer means
// (<name>.stats.yaml), for `strata compare --variance` and `strata test`.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/pass_progress.h"
#include "cli/session.h"
#include "measure/golden.h"

namespace strata::app {

void addReferenceCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string graph, outDir, size;
    uint32_t seed = 1000;
    int estimates = 16, passes = 1;
    double trim = 0.02;
    WorkBudget budget;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = cli.add_subcommand(
      "reference", "Render a statistical golden reference (mean, variance, layer means)");
  cmd->add_option("graph", o->graph, "graph file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->outDir, "folder for the reference files")->required();
  cmd->add_option("--size", o->size, "image size WxH for every Camera");
  cmd->add_option("--seed", o->seed, "first seed (default 1000)");
  cmd->add_option("--estimates", o->estimates, "independent estimates (default 16)")
      ->check(CLI::Range(2, 100000));
  const RenamedOption passes =
      addRenamedOption(cmd, "--passes", "--frames", o->passes,
                       "progressive accumulation passes per estimate (default 1)",
                       "progressive accumulation passes")
          .check(CLI::Range(1, 1000000));
  cmd->add_option("--trim", o->trim,
                  "fraction cut at each end for the trimmed layer means (default 0.02)")
      ->check(CLI::Range(0.0, 0.49));
  addWorkBudgetOptions(cmd, o->budget);
  cmd->callback([o, passes, &exitCode] {
    std::string bad = checkRenamed({passes});
    if (bad.empty()) bad = checkWorkBudget(o->budget);
    if (!bad.empty()) {
      std::cerr << "strata reference: " << bad << "\n";
      exitCode = 1;
      return;
    }
    auto g = loadForRun(o->graph, {{}, o->size});
    if (!g) {
      exitCode = 1;
      return;
    }
    auto session = GpuSession::open();
    if (!session) {
      exitCode = 2;
      return;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(o->outDir, ec);
    const fs::path scratch = fs::path(o->outDir) / ".estimates";
    fs::create_directories(scratch, ec);
    try {
      EstimateRenderer r(session->gpu(), scratch.string());
      PassProgress progress;
      r.setWork(o->budget, &progress);
      const auto refs = buildReference(r, *g, o->seed, o->estimates, o->passes, o->trim,
                                       scratch.string(), [&](int i) {
                                         progress.clear();
                                         std::printf("\restimate %d/%d", i, o->estimates);
                                         std::fflush(stdout);
                                       });
      std::printf("\n");
      for (const auto& [file, res] : refs) {
        writeReference(o->outDir, file, res);
        const std::string stem = fs::path(file).stem().string();
        std::printf("wrote %s, %s.var.exr and %s.stats.yaml\n",
                    (fs::path(o->outDir) / file).c_str(), stem.c_str(), stem.c_str());
      }
    } catch (const Cancelled& e) {
      std::cerr << "\nstrata reference: interrupted: " << e.what() << "\n";
      exitCode = kInterruptedExit;
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      exitCode = 1;
    }
    fs::remove_all(scratch, ec);
  });
}

}  // namespace strata::app
