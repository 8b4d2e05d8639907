#include "cli/render_shot.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "anim/animation.h"
#include "cli/session.h"
#include "cli/shot_movie.h"
#include "graph/graph_animation.h"
#include "nodes.h"

namespace strata::app {

RunSettings passOf(const RunSettings& first, int pass, int passes) {
  RunSettings rs = first;
  if (first.shotPass >= 0) rs.shotPass = first.shotPass + pass;
  rs.shotFrameStart = first.shotFrameStart && pass == 0;
  rs.writeOutputs = first.writeOutputs && pass + 1 == passes;
  return rs;
}

RunReport renderImage(Executor& exec, const RunSettings& rs, int passes, PassProgress& progress) {
  RunReport r;
  for (int f = 0; f < passes; ++f) {
    RunSettings pass = passOf(rs, f, passes);
    pass.frame = rs.frame + f;
    const RunReport fr = exec.run(pass);
    progress.clear();
    if (passes > 1 && isatty(fileno(stderr)))
      std::fprintf(stderr, "\r    pass %d/%d", f + 1, passes);
    if (f == 0) r = fr;
    if (pass.writeOutputs) {
      r.files = fr.files;
      r.samples = fr.samples;
      r.notes = fr.notes;
    }
  }
  if (passes > 1 && isatty(fileno(stderr))) std::fprintf(stderr, "\n");
  return r;
}

void setShotReuse(RunSettings& rs, const anim::Animation& a, int history, int64_t frame, int passes,
                  bool continues, int64_t from) {
  rs.reuseAcrossViews = true;
  rs.shotHistory = history;
  rs.shotFrameStart = continues;
  rs.shotPass = anim::shotPass(a, frame, passes, 0);
  rs.frameTarget = 0;  // a carried estimate holds more passes than one frame's
  rs.header.push_back({"reuse_history", std::to_string(history)});
  rs.header.push_back({"reuse_from_frame", std::to_string(from)});
}

bool renderShot(const Graph& g, const RenderRequest& r, const ShotRequest& s, GpuServices& gpu,
                PassProgress& progress) {
  if (!g.animation) {
    std::cerr << g.file << ": --shot needs an 'animation:' section (the graph is a still)\n";
    return false;
  }
  const anim::Animation& a = *g.animation;
  std::vector<int64_t> frames;
  if (const std::string e = anim::shotFrames(a, s.range, s.step, frames); !e.empty()) {
    std::cerr << g.file << ": " << e << "\n";
    return false;
  }
  const Registry& reg = builtinRegistry();
  Executor exec(gpu, reg);
  // Reuse along the shot: the frames before the range that are rendered first, unwritten, as
  // its history (every step-th, as the range itself).
  const int reuse = s.reuse >= 0 ? s.reuse : a.reuseHistory;
  const int64_t warmupFrames = s.warmup >= 0 ? s.warmup : a.reuseWarmup;
  const std::vector<int64_t> warmup =
      reuse > 0 ? anim::warmupFrames(a, frames.front(), s.step, warmupFrames)
                : std::vector<int64_t>{};
  if (!warmup.empty())
    std::printf("    reuse along the shot: %zu frame(s) before %lld rendered first as history\n",
                warmup.size(), static_cast<long long>(frames.front()));
  const int64_t firstWritten = frames.front();
  frames.insert(frames.begin(), warmup.begin(), warmup.end());
  int pass = 0;  // every pass of the render, history frames included: each a new RunSettings::frame
  const auto t0 = std::chrono::steady_clock::now();
  // Each Output's PNG name as written, and the frames it gave, for the MP4 previews.
  std::map<std::string, std::vector<std::string>> pngs;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int64_t frame = frames[i];
    Graph gf = g;
    if (const std::string e = applyAnimationFrame(gf, reg, frame); !e.empty()) {
      std::cerr << g.file << ": " << e << "\n";
      return false;
    }
    for (auto& n : gf.nodes) {
      if (n.type != "Output") continue;
      for (const char* key : {"path", "png"})
        if (const ParamSpec* p = n.param(key))
          if (const auto* text = std::get_if<std::string>(&p->value)) {
            if (std::string(key) == "png") pngs[*text];
            n.setParam(key, anim::framePath(*text, frame));
          }
    }
    const bool history = i < warmup.size();
    // With reuse the render's seed stays (an estimate carried to the next frame must stay one
    // estimate) and each pass draws the samples of its index in the whole shot: new ones every
    // frame, the same ones whichever range renders the frame.
    RunSettings rs = runSettingsFor(
        gf, reuse > 0 || s.sameSeed ? r.seed : anim::frameSeed(r.seed, frame), r.outDir);
    rs.work = r.budget;
    rs.observer = &progress;
    rs.header = shotHeader(a, frame, r.seed);
    if (reuse > 0) {
      setShotReuse(rs, a, reuse, frame, r.passes, i > 0, frames.front());
      rs.frame = pass;
    }
    pass += r.passes;
    try {
      exec.setGraph(gf);
      if (history) {  // its passes, nothing written
        rs.writeOutputs = false;
        renderImage(exec, rs, r.passes, progress);
        continue;
      }
      const RunReport rep = renderImage(exec, rs, r.passes, progress);
      const double spent =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double left = spent / double(i + 1) * double(frames.size() - i - 1);
      std::printf("    frame %lld (%zu/%zu): %s so far, %s left\n", static_cast<long long>(frame),
                  i + 1 - warmup.size(), frames.size() - warmup.size(), duration(spent).c_str(),
                  duration(left).c_str());
      for (const auto& w : rep.warnings) std::fprintf(stderr, "    warning: %s\n", w.c_str());
      for (const auto& f : rep.files) {
        std::printf("    wrote %s\n", f.c_str());
        // By the whole path: two Outputs may write one name to different folders.
        for (auto& [pattern, list] : pngs) {
          const std::filesystem::path want(anim::framePath(pattern, frame));
          const std::filesystem::path full =
              want.is_absolute()
                  ? want
                  : std::filesystem::path(rs.outputDir.empty() ? rs.graphDir : rs.outputDir) / want;
          if (std::filesystem::path(f).lexically_normal() == full.lexically_normal())
            list.push_back(f);
        }
      }
      if (r.profile) printTimings(rep);
      std::fflush(stdout);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      progress.clear();
      std::cerr << g.file << ": frame " << frame << ": " << e.what() << "\n";
      return false;
    }
  }
  if (s.movie) {
    char range[64] = "";
    if (!s.range.empty() || s.step != 1)
      std::snprintf(range, sizeof range, "%04lld-%04lld", static_cast<long long>(firstWritten),
                    static_cast<long long>(frames.back()));
    for (const auto& [pattern, list] : pngs) {
      if (list.empty()) continue;
      const std::string dir = std::filesystem::path(list.front()).parent_path().string();
      const std::string name = std::filesystem::path(pattern).filename().string();
      const MovieResult m = writeShotMovie(
          list, a.fps, s.step, anim::moviePath((dir.empty() ? "" : dir + "/") + name, range));
      std::printf("    %s\n", m.message.c_str());
    }
  }
  return true;
}

}  // namespace strata::app
