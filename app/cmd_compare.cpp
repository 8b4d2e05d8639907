// strata compare A B : per-layer error metrics; exit status by threshold (golden tests).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "io/image_compare.h"
#include "io/image_io.h"

namespace strata::app {

void addCompareCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string a, b, diff, variance;
    double maxRmse = -1, z = 4.0, maxOutliers = 0.01;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd =
      cli.add_subcommand("compare", "Compare two images layer by layer (B is the reference)");
  cmd->add_option("a", o->a, "image to check")->required();
  cmd->add_option("b", o->b, "reference image")->required();
  cmd->add_option("--diff", o->diff, "write |A − B| of the first layer as an image (PNG or EXR)");
  cmd->add_option("--max-rmse", o->maxRmse, "fail (exit 1) when any layer's RMSE exceeds this");
  cmd->add_option(
      "--variance", o->variance,
      "B is a reference mean and this its per-pixel variance (from `strata reference`): "
      "judge A per pixel by a z-test instead of RMSE");
  cmd->add_option("--z", o->z, "with --variance: |z| above this is an outlier (default 4)");
  cmd->add_option("--max-outliers", o->maxOutliers,
                  "with --variance: a layer fails above this fraction of outliers (default 0.01)");
  cmd->callback([o, &exitCode] {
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
        const auto it = v.attributes.find("strata:estimates");
        const int estimates = it == v.attributes.end() ? 1 : std::atoi(it->second.c_str());
        std::printf("\nz-test against the reference mean (%d estimates), |z| > %g is an outlier:\n",
                    estimates, o->z);
        std::printf("%-20s %12s %10s %10s\n", "layer", "outliers", "max_z", "mean_z");
        for (const auto& l : io::compareStatistical(a, b, v, estimates, o->z, o->maxOutliers)) {
          fail |= !l.pass;
          std::printf("%-20s %11.3f%% %10.2f %10.3f%s\n", l.layer.c_str(), 100 * l.outlierFraction,
                      l.maxZ, l.meanZ, l.pass ? "" : "  FAIL");
        }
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
