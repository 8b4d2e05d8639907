#pragma once
// Statistical golden tests as the `strata test` and `strata reference` commands run them: the
// settings file of a test, rendering estimates of a graph in one executor, building a
// reference, and judging one estimate against it (the statistics are stats/golden_stats.h's and
// io/image_compare.h's; this file only renders, reads and writes).
//
// Layout of a test named NAME (in any folder):
//   NAME.golden.yaml   the settings (graph, size, estimates, passes, seeds, false-alarm rate)
//   NAME/              its references, written by `strata test --update`: for every EXR the
//                      graph writes, FILE.exr (per-pixel mean), FILE.var.exr (variance of one
//                      estimate) and FILE.stats.yaml (each estimate's layer means)
//   NAME.yaml          the graph, unless the settings name another (`graph:`)
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "exec/executor.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "stats/golden_stats.h"

namespace strata::app {

// A deliberate change that must turn `fails` red (the test's own power check).
struct Perturbation {
  std::string name;
  std::vector<std::string> sets;   // node.param=value, as --set takes them
  std::vector<std::string> fails;  // layers that must fail
  bool quick = false;              // part of the short check (`--perturb --quick`)
};

struct GoldenSettings {
  std::string file;  // the settings file
  std::string name;  // NAME
  std::string graph;
  std::string referenceDir;
  std::string size = "64x64";
  int estimates = 64;
  int testEstimates = 8;  // R: independent estimates a run averages
  int passes = 1;         // progressive accumulation passes per estimate
  // A shot's graph: the frame of its animation the test renders (its tracks applied); none
  // renders the graph's own values.
  std::optional<int64_t> shotFrame;
  double trim = 0.02;  // the trimmed mean's cut at each end
  uint32_t seed = 7;
  uint32_t referenceSeed = 1000;
  double falseAlarm = 1e-4;  // per graph, over all its layer-mean tests (Bonferroni)
  double power = 0.9;
  double z = 5;
  double maxOutliers = 0.02;
  std::vector<Perturbation> perturbations;
  // Said once where the settings are read (file:line:col: note: ...): an old spelling that still
  // works, `frames` for `passes`.
  std::vector<std::string> notes;
};

// Throws Error (file:line:col and what would be valid) on any problem.
GoldenSettings loadGoldenSettings(const std::string& path);
// The settings file `--update` writes for a graph that has none (defaults, graph beside it or
// named relative to it).
std::string defaultGoldenSettings(const std::string& graphRelative);
// NAME.golden.yaml for a graph NAME.yaml.
std::string settingsPathForGraph(const std::string& graph);

// Renders estimates of graphs in one executor, so that what does not change between seeds and
// variants (the volume, the environment, the first hit) is loaded and run once.
// printf-style text of one number, for the settings' errors and the verdict table.
std::string fmt(const char* f, double x);

class EstimateRenderer {
 public:
  EstimateRenderer(GpuServices& gpu, std::string outputDir);
  // `passes` progressive accumulation passes with `seed`; returns every EXR the graph's Outputs
  // wrote, by file name. Throws Error.
  std::map<std::string, io::Image> render(const Graph& g, uint32_t seed, int passes);
  // `count` estimates, seeds seed .. seed + count − 1.
  std::vector<std::map<std::string, io::Image>> render(const Graph& g, uint32_t seed, int count,
                                                       int passes);
  const std::string& outputDir() const { return outputDir_; }
  // The work budget and the progress/cancel observer every estimate runs with.
  void setWork(const WorkBudget& budget, WorkObserver* observer) {
    budget_ = budget;
    observer_ = observer;
  }

 private:
  Executor exec_;
  WorkBudget budget_;
  WorkObserver* observer_ = nullptr;
  std::string outputDir_;
  std::vector<std::string> lastFiles_;
};

// M estimates (seeds seed, seed + 1, ...) folded into one reference per EXR file.
// The estimates wait in `scratchDir` until the reference's coverage is known.
std::map<std::string, stats::ReferenceBuilder::Result> buildReference(
    EstimateRenderer& r, const Graph& g, uint32_t seed, int estimates, int passes, double trim,
    const std::string& scratchDir, const std::function<void(int)>& progress);
// Writes FILE.exr, FILE.var.exr and FILE.stats.yaml for each, atomically.
void writeReference(const std::string& dir, const std::string& file,
                    const stats::ReferenceBuilder::Result& r);

// One layer's verdict: the per-pixel outlier test and the layer-mean test of each channel.
struct LayerVerdict {
  std::string file, layer;
  io::StatLayer pixels;
  std::vector<stats::MeanTest> means;  // channels with noise; empty for deterministic layers
  bool pass = true;
};

struct Verdict {
  std::vector<LayerVerdict> layers;
  std::vector<std::string> problems;  // missing files or layers, mismatched references
  bool pass = true;
  int estimates = 0;      // the reference's M
  int testEstimates = 1;  // R
};

// Adds one file's layers to `v`: the per-pixel test of the estimates' mean, and the layer-mean
// tests when `stats` is given (their bounds wait for finishVerdict, which sees the graph's
// whole family of tests).
void judgeFile(Verdict& v, const std::string& file, const std::vector<const io::Image*>& rendered,
               const io::Image& mean, const io::Image& variance, const stats::ReferenceStats* stats,
               const GoldenSettings& s);
// The per-pixel mean of estimates (same size and channels).
io::Image averageOf(const std::vector<const io::Image*>& estimates);
void finishVerdict(Verdict& v, const GoldenSettings& s);

// Judges rendered files against the references in `referenceDir`: every reference file must
// have been rendered, every layer passes both tests. Mean-test bounds are Bonferroni over all
// layer-mean tests of the graph at `falseAlarm`.
using Estimates = std::vector<std::map<std::string, io::Image>>;
Verdict judge(const Estimates& rendered, const std::string& referenceDir, const GoldenSettings& s);

// For each failing layer: NAME.LAYER.z.png (per-pixel z) and NAME.LAYER.diff.png (|a − b|) in
// `dir`. Returns the paths written.
std::vector<std::string> writeFailureImages(const Estimates& rendered, const Verdict& v,
                                            const std::string& referenceDir, const std::string& dir,
                                            double zLimit);

// The per-layer table (layer, channel, coverage, bias, t against its bound, smallest
// detectable bias, outliers) as text.
std::string verdictTable(const Verdict& v, const GoldenSettings& s);
// One line per failing layer: what failed and by how much.
std::vector<std::string> failureLines(const Verdict& v, const GoldenSettings& s);

}  // namespace strata::app
