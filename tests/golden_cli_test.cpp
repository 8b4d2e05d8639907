// `strata test` as a user runs it, on the analytic sphere: --update writes a settings file and
// the references, a run passes the unchanged graph and fails a biased one with its z-map and
// difference image, JUnit XML for CI, perturbations that must turn red, and clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/test_support.h"

using namespace strata;

namespace {

std::string sphere(double kd) {
  return "strata: 1\nname: ball\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  cam: {type: Camera, width: 64, height: 64, azimuth: 30, elevation: 20, distance: "
         "1.6}\n"
         "  surf: {type: Surfaces, iso: [0.5], kd: " +
         std::to_string(kd) +
         ", ks: 0.3}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 16, "
         "specular_samples: 8}\n"
         "  comp: {type: Composite, layers: [beauty.diffuse, beauty.specular]}\n"
         "  out: {type: Output, image: comp, path: ball.exr, layers: [beauty.diffuse, "
         "beauty.specular, hit.depth]}\n";
}

const char* kSettings =
    "strata_test: 1\nsize: 24x24\nestimates: 16\ntest_estimates: 2\npasses: 1\nseed: 7\n"
    "reference_seed: 1000\nfalse_alarm: 1e-4\npower: 0.9\n"
    "perturbations:\n"
    "  - {name: albedo -20%, set: [\"surf.kd=0.64\"], fails: [diffuse]}\n"
    "  - {name: nothing, set: [\"surf.kd=0.8\"], fails: [diffuse]}\n";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(StrataTest, UpdateThenPassThenCatchABiasWithImagesAndJUnit) {
  test::TempDir dir;
  namespace fs = std::filesystem;
  test::writeText(dir.file("ball.yaml"), sphere(0.8));
  std::string out;
  // No test yet: a run says how to make one; --update makes one.
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.yaml") + " -o " + dir.file("o"), &out), 1);
  EXPECT_NE(out.find("no golden test beside it"), std::string::npos) << out;
  EXPECT_NE(out.find("0 passed, 1 failed"), std::string::npos) << out;
  ASSERT_EQ(
      test::runStrata("test " + dir.file("ball.yaml") + " --update -o " + dir.file("o"), &out), 0)
      << out;
  EXPECT_TRUE(fs::exists(dir.file("ball.golden.yaml"))) << out;
  // Smaller than the defaults, and with perturbations, for a quick test; update again.
  test::writeText(dir.file("ball.golden.yaml"), kSettings);
  ASSERT_EQ(test::runStrata(
                "test " + dir.file("ball.golden.yaml") + " --update -o " + dir.file("o"), &out),
            0)
      << out;
  EXPECT_NE(out.find("UPDATED  ball: 16 estimates x 1 passes at 24x24"), std::string::npos) << out;
  EXPECT_NE(out.find("moved from the old reference"), std::string::npos) << out;
  for (const char* f : {"ball/ball.exr", "ball/ball.var.exr", "ball/ball.stats.yaml"})
    EXPECT_TRUE(fs::exists(dir.file(f))) << f;

  // The unchanged graph passes; a folder finds its tests.
  EXPECT_EQ(test::runStrata("test " + dir.path().string() + " -o " + dir.file("o") + " --junit " +
                                dir.file("pass.xml"),
                            &out),
            0)
      << out;
  EXPECT_NE(out.find("PASS  ball"), std::string::npos) << out;
  EXPECT_NE(out.find("1 passed, 0 failed"), std::string::npos) << out;
  const std::string pass = read(dir.file("pass.xml"));
  EXPECT_NE(pass.find("<testcase classname=\"golden\" name=\"ball\""), std::string::npos) << pass;
  EXPECT_EQ(pass.find("<failure"), std::string::npos) << pass;

  // 20% less albedo: red, with the diffuse layer named, its images, and a JUnit failure.
  test::writeText(dir.file("ball.yaml"), sphere(0.64));
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml") + " -o " + dir.file("o") +
                                " --junit " + dir.file("fail.xml"),
                            &out),
            1)
      << out;
  EXPECT_NE(out.find("FAIL  ball"), std::string::npos) << out;
  EXPECT_NE(out.find("diffuse: mean -"), std::string::npos) << out;
  EXPECT_NE(out.find("0 passed, 1 failed"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir.file("o/ball/ball.diffuse.z.png"))) << out;
  EXPECT_TRUE(fs::exists(dir.file("o/ball/ball.diffuse.diff.png"))) << out;
  EXPECT_FALSE(fs::exists(dir.file("o/ball/ball.depth.z.png")));  // depth did not change
  const std::string fail = read(dir.file("fail.xml"));
  EXPECT_NE(fail.find("failures=\"1\""), std::string::npos) << fail;
  EXPECT_NE(fail.find("<failure message=\""), std::string::npos) << fail;
  EXPECT_NE(fail.find("diffuse: mean -"), std::string::npos) << fail;
  // --update says how far the layers moved: diffuse by about −20%, depth not at all.
  EXPECT_EQ(test::runStrata(
                "test " + dir.file("ball.golden.yaml") + " --update -o " + dir.file("o"), &out),
            0);
  const size_t at = out.find("      diffuse        diffuse.");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string line = out.substr(at, out.find('\n', at) - at);
  EXPECT_TRUE(line.find(" -20.") != std::string::npos || line.find(" -19.") != std::string::npos)
      << line;
  test::writeText(dir.file("ball.yaml"), sphere(0.8));
}

TEST(StrataTest, PerturbationsMustTurnTheirLayersRed) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere(0.8));
  test::writeText(dir.file("ball.golden.yaml"), kSettings);
  std::string out;
  ASSERT_EQ(test::runStrata(
                "test " + dir.file("ball.golden.yaml") + " --update -o " + dir.file("o"), &out),
            0)
      << out;
  // The albedo perturbation is caught; the one that changes nothing is not, and says so.
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml") + " --perturb -o " +
                                dir.file("o") + " --markdown " + dir.file("power.md"),
                            &out),
            1)
      << out;
  EXPECT_NE(out.find("PASS  ball                   [albedo -20%] turns diffuse red in 1 of 1"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("FAIL  ball                   [nothing] turns diffuse red in 0 of 1"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("2 passed, 1 failed"), std::string::npos) << out;
  const std::string md = read(dir.file("power.md"));
  EXPECT_NE(md.find("| ball | 16 / 2 | albedo -20% | diffuse | 1 of 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ball | 16 / 2 | unchanged | nothing | 0 of 1 |"), std::string::npos) << md;
}

TEST(StrataTest, BadSettingsAreClearErrors) {
  test::TempDir dir;
  test::writeText(dir.file("ball.yaml"), sphere(0.8));
  std::string out;
  test::writeText(dir.file("ball.golden.yaml"), "strata_test: 1\nestimatez: 8\n");
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml"), &out), 1);
  EXPECT_NE(out.find("ball.golden.yaml:2:1: unknown key 'estimatez'"), std::string::npos) << out;
  test::writeText(dir.file("ball.golden.yaml"),
                  "strata_test: 1\nseed: 1003\nreference_seed: 1000\nestimates: 8\n");
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml"), &out), 1);
  EXPECT_NE(out.find("overlap the reference's"), std::string::npos) << out;
  test::writeText(dir.file("ball.golden.yaml"), "strata_test: 1\npower: 1.5\n");
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml"), &out), 1);
  EXPECT_NE(out.find("'power' must be strictly between 0 and 1, got 1.5"), std::string::npos)
      << out;
  // References missing: the run fails and says how to make them.
  test::writeText(dir.file("ball.golden.yaml"), "strata_test: 1\nsize: 8x8\n");
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml") + " -o " + dir.file("o"), &out),
            1);
  EXPECT_NE(out.find("no references in"), std::string::npos) << out;
  // A shot frame for a graph without a shot, and one outside its frames.
  test::writeText(dir.file("ball.golden.yaml"), "strata_test: 1\nsize: 8x8\nshot_frame: 3\n");
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml") + " -o " + dir.file("o"), &out),
            1);
  EXPECT_NE(out.find("shot_frame 3: the graph"), std::string::npos) << out;
  EXPECT_NE(out.find("has no animation"), std::string::npos) << out;
  test::writeText(dir.file("ball.yaml"),
                  sphere(0.8) +
                      "animation:\n  frames: [1, 2]\n  tracks:\n    cam.azimuth: "
                      "[[1, 0], [2, 10]]\n");
  EXPECT_EQ(test::runStrata("test " + dir.file("ball.golden.yaml") + " -o " + dir.file("o"), &out),
            1);
  EXPECT_NE(out.find("shot_frame 3 is outside the animation's frames 1-2"), std::string::npos)
      << out;
  EXPECT_EQ(test::runStrata("test --help", &out), 0);
  EXPECT_NE(out.find("--junit"), std::string::npos) << out;
}
