// Work in bounded chunks (exec/chunked_work.h): a chunked frame is the same bits as one
// dispatch, a cut the driver makes is caught (an error when it cannot be split away, a redone
// frame when it can), and the variance of every marching layer falls with its sample count
// as the estimator's math says past the point where llvmpipe's loop limiter used to cut it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>

#include "exec/executor.h"
#include "gl/shader_library.h"
#include "nodes.h"
#include "sample_counter.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

// The llvmpipe limit the issue measured: gallivm's LP_MAX_TGSI_LOOP_ITERATIONS.
constexpr int64_t kLlvmpipeLimit = 65535;

bool driverHasLimit() {
  return test::gpu().loopLimit() > 0;
}

// Every stochastic marching pass and the LightCache, on nested spheres, 8×8 pixels: small
// enough for a fine budget to cut each into many chunks.
std::string allPasses() {
  return "strata: 1\nname: chunks\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [24, 24, 24]}\n"
         "  cam: {type: Camera, width: 8, height: 8, azimuth: 30, elevation: 20, distance: 1.1}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.05], [1, 0.05]]}\n"
         "  surf: {type: Surfaces, iso: [0.3, 0.6], kt: 0.9, q: 4}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  paper: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 9, "
         "specular_samples: 7}\n"
         "  mis: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 9, "
         "specular_samples: 7, sampler: mis}\n"
         "  imp: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 9, "
         "specular_samples: 7, sampler: importance}\n"
         "  ao: {type: AmbientOcclusion, hit: hit, rays: 13, steps: 6}\n"
         "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 5, "
         "secondary: 3}\n"
         "  scm: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 5, "
         "secondary: 3, sampler: mis, lobe: phong, random: r2}\n"
         "  fast: {type: FastScatter, hit: hit, environment: sky, transfer: tf, primary: 5}\n"
         "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 5}\n"
         "  glowm: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 5, "
         "sampler: mis}\n"
         "  cache: {type: LightCache, volume: vol, transfer: tf, environment: sky, resolution: 6, "
         "directions: 40}\n"
         "  cached: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 5, "
         "light_cache: cache}\n"
         "  comp: {type: Composite, layers: [paper.diffuse, paper.specular, mis.diffuse, "
         "mis.specular, imp.diffuse, imp.specular, ao, sc, scm, fast, glow, glowm, cached]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

const std::vector<std::pair<std::string, std::string>> kOutputs = {
    {"hit", "position"},      {"hit", "normal"},        {"paper", "diffuse"},
    {"paper", "specular"},    {"mis", "diffuse"},       {"mis", "specular"},
    {"imp", "diffuse"},       {"imp", "specular"},      {"ao", "ao"},
    {"sc", "scatter"},        {"sc", "attenuation"},    {"scm", "scatter"},
    {"fast", "scatter"},      {"glow", "transmission"}, {"glowm", "transmission"},
    {"glowm", "attenuation"}, {"cached", "scatter"}};

struct Render {
  std::vector<test::Pixels> layers;  // kOutputs, in order
  std::vector<test::Pixels> variances;
  int64_t dispatches = 0;
};

Render renderAll(const RunSettings& base, int frames) {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(allPasses(), dir.path().string()));
  RunSettings rs = base;
  rs.graphDir = rs.outputDir = dir.path().string();
  rs.writeOutputs = false;
  const int64_t before = test::gpu().counters().dispatches;
  for (int f = 0; f < frames; ++f) {
    rs.frame = f;
    exec.run(rs);
  }
  Render r;
  r.dispatches = test::gpu().counters().dispatches - before;
  for (const auto& [node, port] : kOutputs) {
    const auto out = exec.output(node, port);
    r.layers.push_back(test::readBack(*out));
    const auto img = std::dynamic_pointer_cast<const ImageResource>(out);
    if (img && img->variance) r.variances.push_back(test::readTexture(*img->variance));
  }
  return r;
}

void expectSameBits(const Render& a, const Render& b) {
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (size_t i = 0; i < a.layers.size(); ++i)
    EXPECT_EQ(0, std::memcmp(a.layers[i].rgba.data(), b.layers[i].rgba.data(),
                             a.layers[i].rgba.size() * sizeof(float)))
        << kOutputs[i].first << "." << kOutputs[i].second;
  ASSERT_EQ(a.variances.size(), b.variances.size());
  for (size_t i = 0; i < a.variances.size(); ++i)
    EXPECT_EQ(0, std::memcmp(a.variances[i].rgba.data(), b.variances[i].rgba.data(),
                             a.variances[i].rgba.size() * sizeof(float)))
        << "variance " << i;
}

// AmbientOcclusion from inside a sphere of radius r = 0.35 (the camera at its centre, every
// pixel on its wall, the normal facing inwards).
std::string insideSphereAo(const std::string& aoParams) {
  return "strata: 1\nname: inside\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
         "  cam: {type: Camera, width: 4, height: 4, distance: 0.05, fov: 40}\n"
         "  sky: {type: Environment, kind: uniform}\n"
         "  surf: {type: Surfaces, iso: [0.3]}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  ao: {type: AmbientOcclusion, hit: hit, " +
         aoParams +
         "}\n"
         "  comp: {type: Composite, layers: [ao]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

}  // namespace

TEST(LoopLimit, TheProbeMeasuresLlvmpipesLimiter) {
  const auto& info = test::gpu().info();
  if (info.renderer.find("llvmpipe") == std::string::npos) {
    EXPECT_GE(test::gpu().loopLimit(), 0) << info.renderer;
    GTEST_SKIP() << "not llvmpipe: " << info.renderer << ", loop limit " << test::gpu().loopLimit();
  }
  EXPECT_EQ(test::gpu().loopLimit(), kLlvmpipeLimit);
}

// The same bits from one dispatch per pass as from chunks of a few samples, tiles of 8×8
// pixels and several frames: chunk boundaries change nothing a pixel computes.
TEST(Chunks, ChunkedFramesAreTheSameBitsAsOneDispatch) {
  RunSettings whole;
  const Render one = renderAll(whole, 2);
  RunSettings fine;
  fine.work.loopPasses = 200;           // a few samples of each pass per chunk
  fine.work.dispatchPasses = 64 * 200;  // one 8×8 tile per dispatch
  const Render many = renderAll(fine, 2);
  // Accumulation and compositing dispatch the same in both; the passes add a hundred or more.
  EXPECT_GT(many.dispatches, one.dispatches + 100) << "the fine budget did not split the work";
  expectSameBits(one, many);
}

// The smallest chunks: one sample each (a budget below any sample's cost), over a 1×1 image.
TEST(Chunks, OneSamplePerChunkAndOnePixelAreTheSameBits) {
  RunSettings whole;
  RunSettings tiny;
  tiny.work.loopPasses = 16;
  tiny.work.dispatchPasses = 1 << 12;
  expectSameBits(renderAll(whole, 1), renderAll(tiny, 1));

  test::TempDir dir;
  std::string yaml = allPasses();
  yaml.replace(yaml.find("width: 8, height: 8"), 19, "width: 1, height: 1");
  auto render = [&](const RunSettings& rs0) {
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(yaml, dir.path().string()));
    RunSettings rs = rs0;
    rs.graphDir = rs.outputDir = dir.path().string();
    rs.writeOutputs = false;
    exec.run(rs);
    std::vector<float> all;
    for (const auto& [node, port] : kOutputs) {
      const auto px = test::readBack(*exec.output(node, port));
      for (float v : px.rgba) {
        EXPECT_TRUE(std::isfinite(v)) << node << "." << port;
        all.push_back(v);
      }
    }
    return all;
  };
  EXPECT_EQ(render(whole), render(tiny));
}

// A chunk bigger than the driver allows, forced past the clamp: the cut is found, the pass
// fails naming itself, its counts and the limit, and no file is written.
TEST(Chunks, AnOversizedChunkIsAnErrorNotASilentImage) {
  if (!driverHasLimit()) GTEST_SKIP() << "this driver has no loop limit";
  test::TempDir dir;
  // AO from inside a sphere, with a reach too short to meet the far wall: every ray runs all
  // its 40 steps, 4096 × 41 loop passes per invocation, over twice the limit.
  const std::string yaml = insideSphereAo("rays: 4096, steps: 40, step_length: 0.1");
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  rs.clampWorkToDriver = false;
  rs.work.loopPasses = int64_t(1) << 30;
  rs.work.dispatchPasses = int64_t(1) << 40;
  rs.splitCutWork = false;
  try {
    exec.run(rs);
    FAIL() << "the cut was not found";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'ao'"), std::string::npos) << m;
    EXPECT_NE(m.find("loop limit (" + std::to_string(test::gpu().loopLimit())), std::string::npos)
        << m;
    EXPECT_NE(m.find("4096 samples"), std::string::npos) << m;
    EXPECT_NE(m.find("no image was written"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.exr")));

  // The same chunk with splitting on: redone in smaller chunks, the same bits as a render
  // planned within the limit from the start.
  rs.splitCutWork = true;
  exec.run(rs);
  const auto redone = test::readBack(*exec.output("ao", "ao"));
  Executor planned(test::gpu(), builtinRegistry());
  planned.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings ok;
  ok.graphDir = ok.outputDir = dir.path().string();
  planned.run(ok);
  EXPECT_EQ(redone.rgba, test::readBack(*planned.output("ao", "ao")).rgba);
}

// A march at a step so fine that one camera ray outruns the limit: FirstHit cannot split a
// ray, so it fails with what to change.
TEST(Chunks, ARayLongerThanTheLimitFailsWithWhatToChange) {
  if (!driverHasLimit()) GTEST_SKIP() << "this driver has no loop limit";
  test::TempDir dir;
  std::string yaml =
      test::sphereScene("iso: [0.3]", "kind: uniform", 8, test::kTwoLayerComposite, "");
  // At 128³ a step of 10⁻³ voxels is 7.8·10⁻⁶ world units: a ray that misses the sphere
  // crosses some 10⁵ steps of the box.
  yaml.replace(yaml.find("surfaces: surf}"), 15, "surfaces: surf, step: 0.001}");
  yaml.replace(yaml.find("dims: [64, 64, 64]"), 18, "dims: [128, 128, 128]");
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  try {
    exec.run(rs);
    FAIL() << "a cut camera ray went unnoticed";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'hit'"), std::string::npos) << m;
    EXPECT_NE(m.find("a camera ray"), std::string::npos) << m;
    EXPECT_NE(m.find("one sample per chunk is as small as chunks get"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.exr")));
}

namespace {

// Per pixel the variance of a layer's first channel over independent seeds, pooled over the
// pixels, with its Satterthwaite degrees of freedom: the pooled sum of M − 1 degree
// chi-squares of unequal scales.
struct Spread {
  double pooled = 0, dof = 0;
  std::vector<double> means;  // per pixel, over the seeds
  int seeds = 0;
};

Spread spreadOver(const std::vector<test::Pixels>& estimates) {
  const size_t m = estimates.size();
  const size_t pixels = estimates[0].rgba.size() / 4;
  Spread out;
  out.seeds = int(m);
  double sum = 0, sumSq = 0;
  for (size_t p = 0; p < pixels; ++p) {
    double mean = 0;
    for (const auto& e : estimates) mean += e.rgba[4 * p];
    mean /= double(m);
    out.means.push_back(mean);
    double ss = 0;
    for (const auto& e : estimates) ss += (e.rgba[4 * p] - mean) * (e.rgba[4 * p] - mean);
    const double s2 = ss / double(m - 1);
    sum += s2;
    sumSq += s2 * s2 / double(m - 1);
  }
  out.pooled = sum;
  out.dof = sumSq > 0 ? sum * sum / sumSq : 0;
  return out;
}

// The layer `node.port` of `yaml` (with COUNT replaced by `count`) under `seeds` seeds.
Spread spreadAt(const std::string& yaml, const std::string& node, const std::string& port,
                int count, int seeds) {
  test::TempDir dir;
  std::string text = yaml;
  for (size_t at; (at = text.find("COUNT")) != std::string::npos;)
    text.replace(at, 5, std::to_string(count));
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(text, dir.path().string()));
  std::vector<test::Pixels> estimates;
  for (int s = 0; s < seeds; ++s) {
    RunSettings rs;
    rs.graphDir = rs.outputDir = dir.path().string();
    rs.writeOutputs = false;
    rs.seed = uint32_t(101 + s);
    exec.run(rs);
    estimates.push_back(test::readBack(*exec.output(node, port)));
  }
  return spreadOver(estimates);
}

// The variance of a plain mean of n i.i.d. samples is σ²/n: at 8n it is an eighth. The log of
// a ratio of two pooled variances has a standard deviation of about √(2/ν₁ + 2/ν₂); 4.5 of
// them bound it (a chance failure about once in 10⁵ runs). A pass the driver cuts to a
// quarter of its samples at 8n shows a ratio near 2, one cut to 70% a ratio near 11, inside
// the bound: so the means are compared too. Both counts estimate the same value, so the sum
// over pixels of the difference of their means is zero within 4.5 of its standard deviation
// √(Σ (s²ₙ + s²₈ₙ) / M); a cut pass loses the light of the samples it skipped.
void expectEightfold(const std::string& yaml, const std::string& node, const std::string& port,
                     int n, int seeds) {
  const Spread low = spreadAt(yaml, node, port, n, seeds);
  const Spread high = spreadAt(yaml, node, port, 8 * n, seeds);
  ASSERT_GT(low.pooled, 0) << "no variance at all: the scene tests nothing";
  ASSERT_GT(high.pooled, 0);
  const double ratio = low.pooled / high.pooled;
  const double sd = std::sqrt(2 / low.dof + 2 / high.dof);
  ASSERT_LT(4.5 * sd, std::log(8.0 / 2.0)) << "too few estimates to tell a cut pass apart";
  EXPECT_NEAR(std::log(ratio), std::log(8.0), 4.5 * sd)
      << node << "." << port << ": variance at " << n << " over " << 8 * n << " samples is "
      << ratio << " (8 expected, ±" << 4.5 * sd << " in log; dof " << low.dof << ", " << high.dof
      << ")";
  double shift = 0, total = 0;
  for (size_t p = 0; p < low.means.size(); ++p) {
    shift += high.means[p] - low.means[p];
    total += high.means[p];
  }
  const double shiftSd = std::sqrt((low.pooled + high.pooled) / double(seeds));
  EXPECT_LT(std::abs(shift), 4.5 * shiftSd)
      << node << "." << port << ": the layer at " << 8 * n << " samples sums to " << total << ", "
      << shift << " away from its sum at " << n << " (4.5 sd: " << 4.5 * shiftSd << ")";
}

// Nested spheres seen close up (every pixel on the outer one), a smooth sky, independent
// random numbers (so the samples are i.i.d. and the variance exactly σ²/n).
std::string closeUp(const std::string& pass) {
  return "strata: 1\nname: ratio\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [24, 24, 24]}\n"
         "  cam: {type: Camera, width: 4, height: 4, azimuth: 30, elevation: 20, distance: 1.0, "
         "fov: 20}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.1], [1, 0.1]]}\n"
         "  surf: {type: Surfaces, iso: [0.3, 0.6], kt: 0.9, q: 2}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n" +
         pass + "  out: {type: Output, image: layer, path: o.exr}\n";
}

}  // namespace

// 8192 rays of 32 steps are four times what llvmpipe lets one invocation loop: uncut, the
// variance is an eighth of 1024 rays'. Inside a sphere of radius r, a ray of reach r from the
// wall is blocked unless cos θ > 1/2: AO is 1/2 everywhere, the most variance a ray can give.
TEST(FullWork, AmbientOcclusionPast4096RaysFallsAsOneOverN) {
  const std::string yaml =
      insideSphereAo("rays: COUNT, steps: 32, step_length: 0.35, offset: 0, random: independent");
  expectEightfold(yaml, "ao", "ao", 1024, 12);
}

// 128 primaries × 96 secondaries at half-voxel steps: 12288 pairs of about 25 loop passes
// each, some five times the limit (16 primaries stay below it).
TEST(FullWork, ScatterPast64PrimariesFallsAsOneOverN) {
  expectEightfold(closeUp("  layer: {type: Scatter, hit: hit, environment: sky, transfer: tf, "
                          "primary: COUNT, secondary: 96, step: 0.5, lobe: phong, random: "
                          "independent}\n"),
                  "layer", "scatter", 16, 12);
}

// 1024 rays through the volume at a tenth of a voxel: six times the limit.
TEST(FullWork, TransmissionFallsAsOneOverN) {
  expectEightfold(closeUp("  layer: {type: Transmission, hit: hit, environment: sky, transfer: "
                          "tf, primary: COUNT, step: 0.1, lobe: phong, random: independent}\n"),
                  "layer", "transmission", 128, 12);
}

// A fine step: one (primary, secondary) pair marches a few hundred steps, so a chunk holds
// one primary's 24 pairs; 32 × 24 pairs are some four times the limit. (Chunks that start
// inside a primary, retracing its first leg, are the bit-for-bit tests' finer budgets.)
TEST(FullWork, ScatterAtAFineStepFallsAsOneOverN) {
  expectEightfold(closeUp("  layer: {type: Scatter, hit: hit, environment: sky, transfer: tf, "
                          "primary: COUNT, secondary: 24, step: 0.05, lobe: phong, random: "
                          "independent}\n"),
                  "layer", "scatter", 4, 12);
}

namespace {

// Runs `exec` until no pass is suspended; returns how many runs that took.
int runToTheEnd(Executor& exec, const RunSettings& rs) {
  int runs = 0;
  for (RunReport r; ++runs < 10000;) {
    r = exec.run(rs);
    if (r.suspended.empty()) break;
    EXPECT_GE(r.suspendedFraction, 0.0);
    EXPECT_LT(r.suspendedFraction, 1.0);
  }
  return runs;
}

std::vector<test::Pixels> layersOf(const Executor& exec) {
  std::vector<test::Pixels> out;
  for (const auto& [node, port] : kOutputs) out.push_back(test::readBack(*exec.output(node, port)));
  return out;
}

// A few samples of each pass per chunk, one 8×8 tile per dispatch: many chunks to stop between.
RunSettings fineChunks(const test::TempDir& dir) {
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  rs.writeOutputs = false;
  rs.work.loopPasses = 200;
  rs.work.dispatchPasses = 64 * 200;
  return rs;
}

}  // namespace

// The editor's time slices: a frame stopped between chunks after every chunk and resumed run
// after run is the same bits as the frame in one run.
TEST(Slices, AFrameResumedRunAfterRunIsTheSameBitsAsOneRun) {
  test::TempDir dir;
  const RunSettings rs = fineChunks(dir);
  Executor whole(test::gpu(), builtinRegistry());
  whole.setGraph(test::graphFromText(allPasses(), dir.path().string()));
  whole.run(rs);

  Executor sliced(test::gpu(), builtinRegistry());
  sliced.setGraph(test::graphFromText(allPasses(), dir.path().string()));
  RunSettings slice = rs;
  slice.sliceMs = 1e-6;  // ends after every chunk
  EXPECT_GT(runToTheEnd(sliced, slice), 20);
  const auto a = layersOf(whole), b = layersOf(sliced);
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].rgba, b[i].rgba) << kOutputs[i].first << "." << kOutputs[i].second;
}

// A parameter change while a frame is in progress abandons its chunks: the frame is the new
// parameters' from its first chunk, the same bits as a fresh render of the edited graph.
TEST(Slices, AnEditAbandonsTheFrameInProgress) {
  test::TempDir dir;
  const RunSettings rs = fineChunks(dir);
  RunSettings slice = rs;
  slice.sliceMs = 1e-6;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(allPasses(), dir.path().string()));
  RunReport r;
  do r = exec.run(slice);
  while (r.suspended != "sc" && !r.suspended.empty());
  ASSERT_EQ(r.suspended, "sc") << "Scatter never ran over several slices";
  r = exec.run(slice);  // a chunk or two further into sc's frame
  ASSERT_EQ(r.suspended, "sc");

  std::string edited = allPasses();
  const std::string from = "primary: 5, secondary: 3}";
  edited.replace(edited.find(from), from.size(), "primary: 6, secondary: 3}");
  exec.setGraph(test::graphFromText(edited, dir.path().string()));
  runToTheEnd(exec, slice);

  Executor fresh(test::gpu(), builtinRegistry());
  fresh.setGraph(test::graphFromText(edited, dir.path().string()));
  fresh.run(rs);
  EXPECT_EQ(test::readBack(*exec.output("sc", "scatter")).rgba,
            test::readBack(*fresh.output("sc", "scatter")).rgba);
}

// The samples-per-ray counters are 64-bit in 32-bit atomics (common/sample_count.glsl): a
// frame of final.yaml's Scatter at 512² takes about 10^10 samples, which a plain uint wrapped
// (it reported 3 samples per ray). 64 invocations add 2^31 − 1 each: 1.4 · 10^11 in all.
TEST(SampleCounter, CountsPast2To32) {
  GpuServices& gpu = test::gpu();  // the context, before any GL call of the test's own
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "common");
  std::filesystem::copy_file(std::string(STRATA_SOURCE_DIR) + "/shaders/common/sample_count.glsl",
                             dir.path() / "common/sample_count.glsl");
  test::writeText(dir.file("count.comp"),
                  "#include \"common/sample_count.glsl\"\n"
                  "layout(local_size_x = 8, local_size_y = 8) in;\n"
                  "void main() { countSamples(0x7FFFFFFFu); countRays(3u); }\n");
  gl::ShaderLibrary lib(dir.path().string());
  auto program = lib.compute("count.comp", {}, "test");
  nodes::SampleCounter counter;
  counter.reset();
  gpu.dispatch2D(program->id(), 8, 8);
  EXPECT_EQ(counter.read(0), 64 * uint64_t(0x7FFFFFFF));
  EXPECT_EQ(counter.read(1), 64 * uint64_t(3));
}
