// strata reference GRAPH -o DIR : the statistical golden reference of a graph. Renders
// --estimates independent estimates (seeds seed, seed+1, ...) at the graph's own sample counts
// and writes, for every EXR the graph writes, the per-pixel mean (same name) and the variance
// of one estimate (<name>.var.exr), for `strata compare --variance`.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "io/image_io.h"
#include "nodes.h"
#include "session.h"

namespace strata::app {

void addReferenceCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string graph, outDir, size;
    uint32_t seed = 1000;
    int estimates = 16;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd =
      cli.add_subcommand("reference", "Render a statistical golden reference (mean and variance)");
  cmd->add_option("graph", o->graph, "graph file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->outDir, "folder for the reference files")->required();
  cmd->add_option("--size", o->size, "image size WxH for every Camera");
  cmd->add_option("--seed", o->seed, "first seed (default 1000)");
  cmd->add_option("--estimates", o->estimates, "independent estimates (default 16)")
      ->check(CLI::Range(2, 100000));
  cmd->callback([o, &exitCode] {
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
      std::map<std::string, std::pair<io::Image, std::vector<double>>>
          acc;  // file → (mean, sum of squares)
      for (int i = 0; i < o->estimates; ++i) {
        Executor exec(session->gpu(), builtinRegistry());
        exec.setGraph(*g);
        const RunSettings rs = runSettingsFor(*g, o->seed + i, scratch.string());
        const RunReport r = exec.run(rs);
        for (const auto& f : r.files) {
          if (fs::path(f).extension() != ".exr") continue;
          io::Image img = io::readImage(f);
          auto& [mean, sq] = acc[fs::path(f).filename().string()];
          if (i == 0) {
            mean = img;
            std::fill(mean.pixels.begin(), mean.pixels.end(), 0.0f);
            sq.assign(img.pixels.size(), 0.0);
          }
          // Welford's update, in double: stable for any number of estimates.
          for (size_t k = 0; k < img.pixels.size(); ++k) {
            const double x = img.pixels[k], m = mean.pixels[k];
            const double m2 = m + (x - m) / (i + 1);
            sq[k] += (x - m) * (x - m2);
            mean.pixels[k] = float(m2);
          }
        }
        std::printf("\restimate %d/%d", i + 1, o->estimates);
        std::fflush(stdout);
      }
      std::printf("\n");
      for (auto& [file, ms] : acc) {
        auto& [mean, sq] = ms;
        io::Image var = mean;
        for (size_t k = 0; k < sq.size(); ++k) var.pixels[k] = float(sq[k] / (o->estimates - 1));
        var.floatChannel.assign(var.channels.size(), true);
        var.attributes["strata:estimates"] = std::to_string(o->estimates);
        mean.attributes["strata:estimates"] = std::to_string(o->estimates);
        mean.floatChannel.assign(mean.channels.size(), true);
        const fs::path stem = fs::path(file).stem();
        io::writeImage((fs::path(o->outDir) / file).string(), mean);
        io::writeImage((fs::path(o->outDir) / (stem.string() + ".var.exr")).string(), var);
        std::printf("wrote %s and %s.var.exr\n", (fs::path(o->outDir) / file).c_str(),
                    stem.c_str());
      }
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      exitCode = 1;
    }
    fs::remove_all(scratch, ec);
  });
}

}  // namespace strata::app
