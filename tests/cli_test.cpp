// The strata command as a user meets it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/image_io.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

std::string sphereGraph(const std::string& name) {
  std::string y = test::sphereScene("iso: [0.5]", "kind: gradient", 24, test::kTwoLayerComposite,
                                    "hit.depth", 4, 4);
  y.replace(y.find("path: o.exr"), 11, "path: " + name + ".exr, png: " + name + ".png");
  return y;
}

struct TradeoffRow {
  double samples = 0, gpuMs = 0, rmse = 0, relMse = 0, bias = 0, stddev = 0;
};

// bench --tradeoff's CSV by subject, in file order; a malformed, non-finite or zero-error row
// fails the test. The header line goes to `header`.
std::map<std::string, std::vector<TradeoffRow>> readTradeoff(const std::string& path,
                                                             std::string& header) {
  std::map<std::string, std::vector<TradeoffRow>> rows;
  std::ifstream csv(path);
  std::getline(csv, header);
  std::string line;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string subject, v;
    std::getline(ss, subject, ',');
    std::vector<double> x;
    while (std::getline(ss, v, ',')) x.push_back(std::stod(v));
    if (x.size() != 6 ||
        !std::all_of(x.begin(), x.end(), [](double e) { return std::isfinite(e); }) ||
        !(x[2] > 0)) {
      ADD_FAILURE() << "bad row: " << line;
      continue;
    }
    rows[subject].push_back({x[0], x[1], x[2], x[3], x[4], x[5]});
  }
  return rows;
}

// The least-squares slope of log RMSE against log samples.
double logLogSlope(const std::vector<TradeoffRow>& rows) {
  double mx = 0, my = 0;
  for (const auto& r : rows)
    mx += std::log(r.samples) / rows.size(), my += std::log(r.rmse) / rows.size();
  double sxy = 0, sxx = 0;
  for (const auto& r : rows) {
    const double x = std::log(r.samples) - mx, y = std::log(r.rmse) - my;
    sxy += x * y;
    sxx += x * x;
  }
  return sxy / sxx;
}

}  // namespace

TEST(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"", "render", "validate", "compare", "bench", "nodes", "batch"}) {
    std::string out;
    EXPECT_EQ(test::runStrata(std::string(cmd) + " --help", &out), 0) << cmd;
    EXPECT_NE(out.find("Usage"), std::string::npos) << cmd;
  }
}

TEST(Cli, BatchRenderGoesOnPastAFailureAndSummarizes) {
  test::TempDir dir;
  test::writeText(dir.file("a.yaml"), sphereGraph("a"));
  test::writeText(dir.file("bad.yaml"), "strata: 1\nname: bad\nnodes:\n  x: {type: Nope}\n");
  test::writeText(dir.file("b.yaml"), sphereGraph("b"));
  std::string out;
  const int rc = test::runStrata("render " + dir.file("a.yaml") + " " + dir.file("bad.yaml") + " " +
                                     dir.file("b.yaml") + " -o " + dir.file("out") + " --profile",
                                 &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("[1/3]"), std::string::npos);
  EXPECT_NE(out.find("[3/3]"), std::string::npos);
  EXPECT_NE(out.find("unknown node type 'Nope'"), std::string::npos) << out;
  EXPECT_NE(out.find("2 rendered, 1 failed"), std::string::npos) << out;
  EXPECT_NE(out.find("gpu ms"), std::string::npos) << out;
  for (const char* f : {"a.exr", "a.png", "b.exr", "b.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.file("out/") + f)) << f;
}

TEST(Cli, SetSeedAndSizeApply) {
  test::TempDir dir;
  test::writeText(dir.file("a.yaml"), sphereGraph("a"));
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("a.yaml") + " -o " + dir.path().string() +
                                " --size 20x10 --seed 5 --set beauty.diffuse_samples=3",
                            &out),
            0)
      << out;
  const io::Image img = io::readImage(dir.file("a.exr"));
  EXPECT_EQ(img.width, 20);
  EXPECT_EQ(img.height, 10);
  EXPECT_EQ(img.attributes.at("strata:seed"), "5");
  EXPECT_NE(img.attributes.at("strata:samples").find("diffuse_samples=3"), std::string::npos);
  EXPECT_EQ(
      test::runStrata("render " + dir.file("a.yaml") + " --set beauty.diffuse_samples=0", &out), 1);
  EXPECT_NE(out.find("out of range"), std::string::npos) << out;
  EXPECT_EQ(test::runStrata("render " + dir.file("a.yaml") + " --size 20by10", &out), 1);
  EXPECT_NE(out.find("--size expects WxH"), std::string::npos) << out;
  // Digits past a 64-bit integer are the same clear error, not a crash (std::stoll threw).
  EXPECT_EQ(
      test::runStrata("render " + dir.file("a.yaml") + " --size 99999999999999999999x1", &out), 1);
  EXPECT_NE(out.find("--size expects WxH (1..16384 each)"), std::string::npos) << out;
}

TEST(Cli, ValidateChecksWithoutRendering) {
  test::TempDir dir;
  test::writeText(dir.file("a.yaml"), sphereGraph("a"));
  std::string out;
  EXPECT_EQ(test::runStrata("validate " + dir.file("a.yaml"), &out), 0) << out;
  EXPECT_NE(out.find(": ok"), std::string::npos);
  EXPECT_TRUE(dir.listing() == std::vector<std::string>{"a.yaml"});
  test::writeText(
      dir.file("m.yaml"),
      "strata: 1\nname: m\nnodes:\n  v: {type: Volume, path: nothere.nii}\n"
      "  c: {type: Composite, layers: []}\n  o: {type: Output, image: c, png: x.png}\n");
  EXPECT_EQ(test::runStrata("validate " + dir.file("m.yaml"), &out), 1);
  EXPECT_NE(out.find("file not found"), std::string::npos) << out;
}

TEST(Cli, CompareReportsLayersAndExitsByThreshold) {
  test::TempDir dir;
  test::writeText(dir.file("a.yaml"), sphereGraph("a"));
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("a.yaml") + " -o " + dir.file("one") + " --seed 1",
                            &out),
            0)
      << out;
  ASSERT_EQ(test::runStrata("render " + dir.file("a.yaml") + " -o " + dir.file("two") + " --seed 2",
                            &out),
            0)
      << out;
  EXPECT_EQ(
      test::runStrata(
          "compare " + dir.file("one/a.exr") + " " + dir.file("one/a.exr") + " --max-rmse 0", &out),
      0)
      << out;
  EXPECT_NE(out.find("PASS"), std::string::npos);
  EXPECT_EQ(test::runStrata("compare " + dir.file("two/a.exr") + " " + dir.file("one/a.exr") +
                                " --max-rmse 1e-9 --diff " + dir.file("d.png"),
                            &out),
            1)
      << out;
  for (const char* l : {"beauty", "depth", "rmse", "rel_mse", "max_abs", "psnr_db", "FAIL"})
    EXPECT_NE(out.find(l), std::string::npos) << l << "\n" << out;
  EXPECT_TRUE(std::filesystem::exists(dir.file("d.png")));
  EXPECT_EQ(test::runStrata("compare " + dir.file("nope.exr") + " " + dir.file("one/a.exr"), &out),
            2);
  EXPECT_NE(out.find("not found"), std::string::npos);
}

TEST(Cli, NodesPrintsTheReferenceFromTheDeclarations) {
  std::string out;
  ASSERT_EQ(test::runStrata("nodes", &out), 0);
  for (const char* t :
       {"## Volume", "## FirstHit", "## IsoBeauty", "## Composite", "## Output", "diffuse_samples"})
    EXPECT_NE(out.find(t), std::string::npos) << t;
}

TEST(Cli, ShippedNodeReferenceIsCurrent) {
  std::string out;
  ASSERT_EQ(test::runStrata("nodes", &out), 0);
  std::ifstream in(STRATA_SOURCE_DIR "/docs/nodes.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(out, doc) << "docs/nodes.md is stale: regenerate with `strata nodes > docs/nodes.md`";
}

TEST(Cli, StatisticalGoldenPassesANewSeedAndCatchesABias) {
  test::TempDir dir;
  const std::string graph = STRATA_SOURCE_DIR "/graphs/sphere.yaml";
  std::string out;
  ASSERT_EQ(
      test::runStrata(
          "reference " + graph + " -o " + dir.file("ref") + " --size 32x32 --estimates 16", &out),
      0)
      << out;
  ASSERT_EQ(
      test::runStrata("render " + graph + " -o " + dir.file("ok") + " --size 32x32 --seed 3", &out),
      0);
  // 10% less diffuse albedo: within the noise of one pixel, plain in the mean z.
  ASSERT_EQ(test::runStrata("render " + graph + " -o " + dir.file("bad") +
                                " --size 32x32 --seed 3 --set surf.kd=0.72",
                            &out),
            0);
  const std::string ref =
      dir.file("ref/sphere.exr") + " --variance " + dir.file("ref/sphere.var.exr");
  EXPECT_EQ(test::runStrata("compare " + dir.file("ok/sphere.exr") + " " + ref, &out), 0) << out;
  EXPECT_EQ(test::runStrata("compare " + dir.file("bad/sphere.exr") + " " + ref, &out), 1) << out;
  EXPECT_NE(out.find("diffuse"), std::string::npos);
}

TEST(Cli, TradeoffSweepsEveryStochasticPassAndConvergesAtTheMonteCarloRate) {
  test::TempDir dir;
  const std::string graph = dir.file("t.yaml");
  // Inside a sphere (field 1 − 2|x|, iso 0.3: radius 0.35), looking at its wall: AO rays of
  // 6 × 2 voxels reach the wall when they leave it at a grazing angle, not when they head for
  // the far side, so AO is a fraction with real variance (outside a convex sphere it is 1).
  test::writeText(graph,
                  "strata: 1\nname: t\nnodes:\n"
                  "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
                  "  sky: {type: Environment, kind: gradient}\n"
                  "  cam: {type: Camera, width: 32, height: 32, distance: 0.15, fov: 60}\n"
                  "  surf: {type: Surfaces, iso: [0.3], ks: 0.3, shininess: 20}\n"
                  "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
                  "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
                  "  ao: {type: AmbientOcclusion, hit: hit, steps: 6, step_length: 2}\n"
                  "  comp: {type: Composite, layers: [beauty.diffuse, beauty.specular, {input: ao, "
                  "mode: multiply}]}\n"
                  "  out: {type: Output, image: comp, path: o.exr}\n");
  std::string out;
  ASSERT_EQ(
      test::runStrata("bench " + graph + " --tradeoff --max-count 32 --seeds 4 -o " + dir.file("t"),
                      &out),
      0)
      << out;
  for (const char* f : {"tradeoff.csv", "tradeoff.md", "tradeoff.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("t/") + f))) << f << "\n" << out;
  // Per subject: log RMSE against log samples has slope −1/2 (independent samples), and the
  // error separates into a small bias and the variance that carries it.
  std::string header;
  const auto rows = readTradeoff(dir.file("t/tradeoff.csv"), header);
  EXPECT_EQ(header, "subject,samples,gpu_ms,rmse,rel_mse,bias,stddev");
  EXPECT_EQ(rows.size(), 4u) << out;  // diffuse, specular, ao, and the composite of all
  for (const auto& [subject, r] : rows) {
    ASSERT_EQ(r.size(), 6u) << subject;  // 1, 2, 4, 8, 16, 32
    EXPECT_NEAR(logLogSlope(r), -0.5, 0.12) << subject;
    EXPECT_LT(r.back().bias, r.back().stddev) << subject;
  }
}

TEST(Cli, TradeoffOfTheScatteringPassesConvergesAtTheMonteCarloRate) {
  // Nested spheres (iso 0.3 outside, 0.6 inside) with a faint medium between: Scatter,
  // FastScatter and Transmission, every layer of each, and their composite.
  test::TempDir dir;
  const std::string graph = dir.file("s.yaml");
  test::writeText(
      graph,
      "strata: 1\nname: s\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [48, 48, 48]}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  tf: {type: TransferFunction, opacity: [[0, 0], [0.5, 0.02], [1, 0.05]]}\n"
      "  cam: {type: Camera, width: 24, height: 24, azimuth: 20, elevation: 10, distance: 1.4}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.6], kt: 0.8, q: 4}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf}\n"
      "  fast: {type: FastScatter, hit: hit, environment: sky, transfer: tf}\n"
      "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf}\n"
      "  comp: {type: Composite, layers: [sc, fast, glow]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n");
  std::string out;
  ASSERT_EQ(
      test::runStrata("bench " + graph + " --tradeoff --max-count 16 --seeds 4 -o " + dir.file("s"),
                      &out),
      0)
      << out;
  std::string header;
  const auto rows = readTradeoff(dir.file("s/tradeoff.csv"), header);
  EXPECT_EQ(rows.size(), 7u) << out;  // 3 passes × (layer, attenuation) + the composite
  for (const auto& [subject, r] : rows)
    EXPECT_NEAR(logLogSlope(r), -0.5, 0.15) << subject << "\n" << out;
}
