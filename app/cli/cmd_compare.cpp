// strata compare A B : per-layer error metrics; exit status by threshold (golden tests).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <filesystem>
#include <optional>

#include "cli/commands.h"
#include "cli/compare_sequence.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "measure/golden.h"
#include "stats/golden_stats.h"

namespace strata::app {

void addCompareCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string a, b, diff, variance, stats, range;
    bool sequence = false;
    double maxRmse = -1, z = 4.0, maxOutliers = 0.01, falseAlarm = 1e-3, power = 0.9;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd =
      cli.add_subcommand("compare", "Compare two images layer by layer (B is the reference)");
  cmd->add_option("a", o->a, "image to check")->required();
  cmd->add_option("b", o->b, "reference image (with --sequence: optional)");
  cmd->add_flag("--sequence", o->sequence,
                "A and B name frame sequences (head.exr for head.0001.exr..., or head.####.exr): "
                "per layer the frame RMSE, the temporal-difference RMSE and the flicker; without "
                "B, the flicker alone");
  cmd->add_option("--range", o->range, "with --sequence: the frames, FIRST-LAST");
  cmd->add_option("--diff", o->diff, "write |A − B| of the first layer as an image (PNG or EXR)");
  cmd->add_option("--max-rmse", o->maxRmse, "fail (exit 1) when any layer's RMSE exceeds this");
  cmd->add_option(
      "--variance", o->variance,
      "B is a reference mean and this its per-pixel variance (from `strata reference`): "
      "judge A per pixel by a z-test and each layer's mean by a t-test instead of RMSE");
  cmd->add_option("--stats", o->stats,
                  "with --variance: the reference's per-estimate layer means (default: "
                  "NAME.stats.yaml beside the variance)");
  cmd->add_option("--false-alarm", o->falseAlarm,
                  "with --variance: chance that an unbiased A fails a layer-mean test, over all "
                  "of them (Bonferroni; default 0.001)")
      ->check(CLI::Range(1e-300, 0.999999));
  cmd->add_option("--power", o->power,
                  "with --variance: the power for which the smallest detectable bias is "
                  "reported (default 0.9)")
      ->check(CLI::Range(1e-6, 0.999999));
  cmd->add_option("--z", o->z, "with --variance: |z| above this is an outlier (default 4)");
  cmd->add_option("--max-outliers", o->maxOutliers,
                  "with --variance: a layer fails above this fraction of outliers (default 0.01)");
  cmd->callback([o, &exitCode] {
    if (o->sequence) {
      if (o->range.empty()) {
        std::cerr << "strata compare: --sequence needs --range FIRST-LAST\n";
        exitCode = 2;
        return;
      }
      exitCode = compareSequence(o->a, o->b, o->range);
      return;
    }
    if (o->b.empty()) {
      std::cerr << "strata compare: a reference image B is needed (or --sequence)\n";
      exitCode = 2;
      return;
    }
    try {
      const io::Image a = io::readImage(o->a);
      const io::Image b = io::readImage(o->b);
      const io::Comparison c = io::compareImages(a, b);
      if (!c.sizeMismatch.empty()) {
        std::cerr << "strata compare: sizes differ (" << c.sizeMismatch << ")\n";
        exitCode = 1;
        return;
      }
      std::printf("%-20s %12s %12s %12s %10s %12s %12s\n", "layer", "rmse", "rel_mse", "max_abs",
                  "psnr_db", "mean_a", "mean_b");
      bool fail = false;
      for (const auto& l : c.layers) {
        const bool over = o->variance.empty() && o->maxRmse >= 0 && !(l.rmse <= o->maxRmse);
        fail |= over;
        std::printf("%-20s %12.6g %12.6g %12.6g %10.2f %12.6g %12.6g%s\n", l.layer.c_str(), l.rmse,
                    l.relMse, l.maxAbs, std::isinf(l.psnr) ? 999.0 : l.psnr, l.meanA, l.meanB,
                    over ? "  FAIL" : "");
      }
      if (!o->variance.empty()) {
        const io::Image v = io::readImage(o->variance);
        const std::string statsPath =
            o->stats.empty() ? stats::statsPathFor(o->variance) : o->stats;
        std::optional<stats::ReferenceStats> stats;
        if (!o->stats.empty() || std::filesystem::exists(statsPath))
          stats = stats::readReferenceStats(statsPath);
        GoldenSettings s;
        s.z = o->z;
        s.maxOutliers = o->maxOutliers;
        s.falseAlarm = o->falseAlarm;
        s.power = o->power;
        Verdict verdict;
        const auto it = v.attributes.find("strata:estimates");
        verdict.estimates = it == v.attributes.end() ? 1 : std::atoi(it->second.c_str());
        if (stats) s.trim = stats->trim;
        judgeFile(verdict, o->a, {&a}, b, v, stats ? &*stats : nullptr, s);
        finishVerdict(verdict, s);
        std::printf(
            "\nagainst the reference of %d estimates: per pixel, |z| > %g is an outlier; "
            "per layer, the mean over covered pixels by a t-test\n",
            verdict.estimates, o->z);
        if (!stats)
          std::printf(
              "(no %s: the reference has no per-estimate layer means, so only the "
              "per-pixel test runs; make it again with `strata reference`)\n",
              statsPath.c_str());
        std::printf("%s", verdictTable(verdict, s).c_str());
        for (const auto& line : failureLines(verdict, s)) std::printf("FAIL %s\n", line.c_str());
        fail |= !verdict.pass;
      }
      for (const auto& l : c.onlyInA) std::printf("%-20s only in %s\n", l.c_str(), o->a.c_str());
      for (const auto& l : c.onlyInB) std::printf("%-20s only in %s\n", l.c_str(), o->b.c_str());
      if (!c.onlyInA.empty() || !c.onlyInB.empty()) fail = true;
      if (!o->diff.empty()) {
        double scale = 1;
        io::writeImage(o->diff, io::differenceImage(a, b, &scale));
        std::printf("difference written to %s (scaled x%.4g)\n", o->diff.c_str(), scale);
      }
      if (fail) {
        std::printf("FAIL\n");
        exitCode = 1;
      } else {
        std::printf("PASS\n");
      }
    } catch (const std::exception& e) {
      std::cerr << "strata compare: " << e.what() << "\n";
      exitCode = 2;
    }
  });
}

}  // namespace strata::app
