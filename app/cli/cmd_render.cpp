// strata render GRAPH... : batch rendering; one failing graph does not stop the others.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/pass_progress.h"
#include "cli/render_shot.h"
#include "cli/session.h"
#include "nodes.h"

namespace strata::app {

void addRenderCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::vector<std::string> graphs, sets;
    std::string outDir, size;
    uint32_t seed = 1;
    int passes = 1;
    bool profile = false;
    WorkBudget budget;
    bool shot = false;
    ShotRequest shotRequest;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = cli.add_subcommand("render", "Render graphs (batch) to their Output files");
  cmd->add_option("graphs", o->graphs, "graph files")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->outDir,
                  "folder for relative output paths (created if missing)");
  cmd->add_option("--set", o->sets, "override a parameter: node.param=value (repeatable)");
  cmd->add_option("--seed", o->seed, "random seed (default 1)");
  cmd->add_option("--size", o->size, "image size WxH for every Camera");
  // One word, one meaning: a frame is a shot's; accumulation has passes (--frames before shots).
  const RenamedOption passes =
      addRenamedOption(cmd, "--passes", "--frames", o->passes,
                       "progressive accumulation: every stochastic pass averages this many passes "
                       "of its samples (with --shot: per frame)",
                       "progressive accumulation passes")
          .check(CLI::Range(1, 100000000));
  cmd->add_flag("--profile", o->profile, "print per-node GPU and CPU times");
  cmd->add_flag("--shot", o->shot,
                "render the graph's animation: one file per frame (NAME.0001.exr, or the "
                "Output path's #### / %04d), each frame's seed from --seed and its number");
  cmd->add_option("--range", o->shotRequest.range,
                  "with --shot: the frames to render, FIRST-LAST or one frame (default: the "
                  "animation's frames)");
  cmd->add_option("--step", o->shotRequest.step, "with --shot: every Nth frame of the range")
      ->check(CLI::Range(int64_t(1), int64_t(1000000)));
  cmd->add_option("--reuse", o->shotRequest.reuse,
                  "with --shot: reuse along the shot, carrying each estimate that may be carried "
                  "from frame to frame with at most N passes of history (0: every frame on its "
                  "own; default: the animation's reuse: history)")
      ->check(CLI::Range(0, 1 << 20));
  cmd->add_option("--warmup", o->shotRequest.warmup,
                  "with --shot and reuse: frames before the range rendered first, unwritten, as "
                  "its history (default: the animation's reuse: warmup)")
      ->check(CLI::Range(int64_t(0), int64_t(1000000)));
  cmd->add_flag("--same-seed", o->shotRequest.sameSeed,
                "with --shot: every frame with --seed itself, not a seed of its own (noise that "
                "sticks to the screen)");
  cmd->add_flag("!--no-mp4", o->shotRequest.movie,
                "with --shot: no MP4 preview of the PNG frames (made where ffmpeg is installed)");
  addWorkBudgetOptions(cmd, o->budget);
  cmd->callback([o, passes, &exitCode] {
    if (const std::string bad = checkRenamed({passes}); !bad.empty()) {
      std::cerr << "strata render: " << bad << "\n";
      exitCode = 1;
      return;
    }
    if (!o->shot &&
        (!o->shotRequest.range.empty() || o->shotRequest.step != 1 || !o->shotRequest.movie ||
         o->shotRequest.reuse >= 0 || o->shotRequest.warmup >= 0 || o->shotRequest.sameSeed)) {
      std::cerr << "strata render: --range, --step, --reuse, --warmup, --same-seed and --no-mp4 "
                   "go with --shot\n";
      exitCode = 1;
      return;
    }
    if (const std::string bad = checkWorkBudget(o->budget); !bad.empty()) {
      std::cerr << "strata render: " << bad << "\n";
      exitCode = 1;
      return;
    }
    if (!o->outDir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(o->outDir, ec);
      if (ec || !std::filesystem::is_directory(o->outDir)) {
        std::cerr << "strata: cannot create output folder '" << o->outDir
                  << "': " << (ec ? ec.message() : "a file of that name exists") << "\n";
        exitCode = 1;
        return;
      }
    }
    std::unique_ptr<GpuSession> session;
    PassProgress progress;
    int failed = 0;
    const size_t n = o->graphs.size();
    for (size_t i = 0; i < n; ++i) {
      const std::string& path = o->graphs[i];
      std::printf("[%zu/%zu] %s\n", i + 1, n, path.c_str());
      std::fflush(stdout);
      auto g = loadForRun(path, {o->sets, o->size});
      if (!g) {
        ++failed;
        continue;
      }
      if (!session && !(session = GpuSession::open())) {
        exitCode = 2;
        return;
      }
      try {
        if (o->shot) {
          const RenderRequest req{o->seed, o->passes, o->outDir, o->budget, o->profile};
          if (!renderShot(*g, req, o->shotRequest, session->gpu(), progress)) ++failed;
          std::fflush(stdout);
          continue;
        }
        const auto t0 = std::chrono::steady_clock::now();
        Executor exec(session->gpu(), builtinRegistry());
        RunSettings rs = runSettingsFor(*g, o->seed, o->outDir);
        rs.work = o->budget;
        rs.observer = &progress;
        exec.setGraph(*g);
        const RunReport r = renderImage(exec, rs, o->passes, progress);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        std::printf("    ok: %zu nodes run", exec.compiled().order.size());
        if (o->passes > 1) std::printf(", %d passes", o->passes);
        if (!exec.compiled().pruned.empty()) {
          std::printf(", pruned:");
          for (const auto& p : exec.compiled().pruned) std::printf(" %s", p.c_str());
        }
        std::printf(", %.0f ms\n", ms);
        for (const auto& w : r.warnings) std::fprintf(stderr, "    warning: %s\n", w.c_str());
        // What the volumes are and how their axes lie: nothing is reoriented silently.
        for (const auto& [k, v] : r.notes) std::printf("    %s: %s\n", k.c_str(), v.c_str());
        for (const auto& f : r.files) std::printf("    wrote %s\n", f.c_str());
        if (o->profile) printTimings(r);
      } catch (const Cancelled& e) {
        progress.clear();
        std::cerr << "strata render: interrupted: " << e.what() << "\n";
        std::printf("%zu rendered, %d failed, interrupted\n", i - failed, failed);
        exitCode = kInterruptedExit;
        return;
      } catch (const std::exception& e) {
        progress.clear();
        std::cerr << e.what() << "\n";
        ++failed;
      }
      std::fflush(stdout);
    }
    std::printf("%zu rendered, %d failed\n", n - failed, failed);
    if (failed) exitCode = 1;
  });
}

}  // namespace strata::app
