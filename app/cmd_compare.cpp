// strata compare A B : per-layer error metrics; exit status by threshold (golden tests).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "io/image_compare.h"
#include "io/image_io.h"

namespace strata::app {

void addCompareCommand(CLI::App& cli, int& exitCode) {
  struct Opts {
    std::string a, b, diff;
    double maxRmse = -1;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = cli.add_subcommand("compare", "Compare two images layer by layer (B is the reference)");
  cmd->add_option("a", o->a, "image to check")->required();
  cmd->add_option("b", o->b, "reference image")->required();
  cmd->add_option("--diff", o->diff, "write |A − B| of the first layer as an image (PNG or EXR)");
  cmd->add_option("--max-rmse", o->maxRmse, "fail (exit 1) when any layer's RMSE exceeds this");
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
      std::printf("%-20s %12s %12s %12s %10s\n", "layer", "rmse", "rel_mse", "max_abs", "psnr_db");
      bool fail = false;
      for (const auto& l : c.layers) {
        const bool over = o->maxRmse >= 0 && !(l.rmse <= o->maxRmse);
        fail |= over;
        std::printf("%-20s %12.6g %12.6g %12.6g %10.2f%s\n", l.layer.c_str(), l.rmse, l.relMse,
                    l.maxAbs, std::isinf(l.psnr) ? 999.0 : l.psnr, over ? "  FAIL" : "");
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
