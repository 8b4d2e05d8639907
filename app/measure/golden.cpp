#include "measure/golden.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/error.h"
#include "cli/session.h"
#include "nodes.h"

namespace strata::app {

namespace fs = std::filesystem;

EstimateRenderer::EstimateRenderer(GpuServices& gpu, std::string outputDir)
    : exec_(gpu, builtinRegistry()), outputDir_(std::move(outputDir)) {}

std::map<std::string, io::Image> EstimateRenderer::render(const Graph& g, uint32_t seed,
                                                          int passes) {
  exec_.setGraph(g);
  RunSettings rs = runSettingsFor(g, seed, outputDir_);
  rs.work = budget_;
  rs.observer = observer_;
  RunReport last;
  for (int pass = 0; pass < passes; ++pass) {
    rs.frame = pass;
    rs.writeOutputs = pass + 1 == passes;
    last = exec_.run(rs);
  }
  // An Output whose inputs did not change is not run again; its files are those of last time.
  if (!last.files.empty()) lastFiles_ = last.files;
  std::map<std::string, io::Image> out;
  for (const auto& f : lastFiles_)
    if (fs::path(f).extension() == ".exr") out[fs::path(f).filename().string()] = io::readImage(f);
  if (out.empty()) throw Error(g.file + ": the graph writes no EXR (an Output with 'path')");
  return out;
}

std::vector<std::map<std::string, io::Image>> EstimateRenderer::render(const Graph& g,
                                                                       uint32_t seed, int count,
                                                                       int passes) {
  std::vector<std::map<std::string, io::Image>> out;
  for (int i = 0; i < count; ++i) out.push_back(render(g, seed + uint32_t(i), passes));
  return out;
}

std::map<std::string, stats::ReferenceBuilder::Result> buildReference(
    EstimateRenderer& r, const Graph& g, uint32_t seed, int estimates, int passes, double trim,
    const std::string& scratchDir, const std::function<void(int)>& progress) {
  std::map<std::string, stats::ReferenceBuilder> builders;
  for (int i = 0; i < estimates; ++i) {
    const auto files = r.render(g, seed + uint32_t(i), passes);
    if (i > 0 && files.size() != builders.size())
      throw Error(g.file + ": estimate " + std::to_string(i + 1) + " wrote other files");
    for (const auto& [name, img] : files) {
      if (i == 0)
        builders.emplace(name, stats::ReferenceBuilder(
                                   trim, (fs::path(scratchDir) / (name + ".spill")).string()));
      const auto b = builders.find(name);
      if (b == builders.end())
        throw Error(g.file + ": estimate " + std::to_string(i + 1) + " wrote other files");
      b->second.add(img, name);
    }
    if (progress) progress(i + 1);
  }
  std::map<std::string, stats::ReferenceBuilder::Result> out;
  for (const auto& [name, b] : builders) {
    auto res = b.finish();
    res.stats.info["graph"] = g.name;
    res.stats.info["seed"] = std::to_string(seed);
    res.stats.info["passes"] = std::to_string(passes);
    res.mean.attributes["strata:passes"] = res.variance.attributes["strata:passes"] =
        std::to_string(passes);
    out[name] = std::move(res);
  }
  return out;
}

void writeReference(const std::string& dir, const std::string& file,
                    const stats::ReferenceBuilder::Result& r) {
  const std::string stem = fs::path(file).stem().string();
  io::writeImage((fs::path(dir) / file).string(), r.mean);
  io::writeImage((fs::path(dir) / (stem + ".var.exr")).string(), r.variance);
  stats::writeReferenceStats((fs::path(dir) / (stem + ".stats.yaml")).string(), r.stats);
}

io::Image averageOf(const std::vector<const io::Image*>& estimates) {
  io::Image m = *estimates.front();
  if (estimates.size() == 1) return m;
  std::vector<double> sum(m.pixels.size(), 0.0);
  for (const io::Image* e : estimates)
    for (size_t k = 0; k < sum.size(); ++k) sum[k] += e->pixels[k];
  for (size_t k = 0; k < sum.size(); ++k) m.pixels[k] = float(sum[k] / double(estimates.size()));
  return m;
}

void judgeFile(Verdict& v, const std::string& file, const std::vector<const io::Image*>& est,
               const io::Image& mean, const io::Image& var, const stats::ReferenceStats* stats,
               const GoldenSettings& s) {
  const int estimates = stats ? stats->estimates : std::max(1, v.estimates);
  v.estimates = estimates;
  v.testEstimates = int(est.size());
  for (const io::Image* e : est)
    if (e->width != mean.width || e->height != mean.height || e->channels != est[0]->channels) {
      v.problems.push_back(file + ": rendered " + std::to_string(e->width) + "x" +
                           std::to_string(e->height) + ", the reference is " +
                           std::to_string(mean.width) + "x" + std::to_string(mean.height));
      return;
    }
  const io::Image a = averageOf(est);
  const io::Comparison cmp = io::compareImages(a, mean);
  for (const auto& l : cmp.onlyInA)
    v.problems.push_back(file + ": layer '" + l + "' has no reference");
  for (const auto& l : cmp.onlyInB)
    v.problems.push_back(file + ": layer '" + l + "' was not rendered");
  std::vector<stats::MeanTest> tests;
  if (stats) {
    try {
      tests = stats::layerMeanTests(est, var, *stats);
    } catch (const std::exception& e) {
      v.problems.push_back(file + ": " + e.what());
    }
  }
  const size_t first = v.layers.size();
  for (const auto& sl :
       io::compareStatistical(a, mean, var, estimates, s.z, s.maxOutliers, int(est.size()))) {
    LayerVerdict lv;
    lv.file = file;
    lv.layer = sl.layer;
    lv.pixels = sl;
    v.layers.push_back(lv);
  }
  for (const auto& t : tests)
    for (size_t li = first; li < v.layers.size(); ++li)
      if (v.layers[li].layer == t.layer) v.layers[li].means.push_back(t);
}

void finishVerdict(Verdict& v, const GoldenSettings& s) {
  // One family per graph: every layer-mean test of every file it writes.
  std::vector<stats::MeanTest> all;
  for (const auto& l : v.layers) all.insert(all.end(), l.means.begin(), l.means.end());
  stats::applyMeanBounds(all, s.falseAlarm, s.power);
  size_t k = 0;
  v.pass = v.problems.empty();
  for (auto& l : v.layers) {
    for (auto& m : l.means) m = all[k++];
    l.pass = l.pixels.pass;
    for (const auto& m : l.means) l.pass = l.pass && m.pass;
    v.pass = v.pass && l.pass;
  }
}

Verdict judge(const Estimates& rendered, const std::string& refDir, const GoldenSettings& s) {
  Verdict v;
  std::vector<std::string> refs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(refDir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.ends_with(".exr") && !n.ends_with(".var.exr")) refs.push_back(n);
  }
  std::sort(refs.begin(), refs.end());
  if (refs.empty()) {
    v.problems.push_back("no references in " + refDir + ": run `strata test --update " + s.file +
                         "` and review them");
    v.pass = false;
    return v;
  }
  for (const auto& [name, img] : rendered.front())
    if (std::find(refs.begin(), refs.end(), name) == refs.end())
      v.problems.push_back(name + " was rendered but has no reference in " + refDir);
  for (const auto& ref : refs) {
    std::vector<const io::Image*> est;
    for (const auto& e : rendered)
      if (const auto it = e.find(ref); it != e.end()) est.push_back(&it->second);
    if (est.size() != rendered.size()) {
      v.problems.push_back("the graph no longer writes " + ref);
      continue;
    }
    const std::string base = (fs::path(refDir) / fs::path(ref).stem()).string();
    io::Image mean, var;
    stats::ReferenceStats stats;
    try {
      mean = io::readImage(base + ".exr");
      var = io::readImage(base + ".var.exr");
      stats = stats::readReferenceStats(base + ".stats.yaml");
    } catch (const std::exception& e) {
      v.problems.push_back(std::string(e.what()) + " (run `strata test --update " + s.file + "`)");
      continue;
    }
    // References written before shots existed name their passes `frames`.
    auto fr = stats.info.find("passes");
    if (fr == stats.info.end()) fr = stats.info.find("frames");
    if (fr != stats.info.end() && fr->second != std::to_string(s.passes)) {
      v.problems.push_back(ref + ": the reference averages " + fr->second +
                           " passes per estimate, the settings say " + std::to_string(s.passes) +
                           " (run --update)");
      continue;
    }
    if (stats.trim != s.trim) {
      v.problems.push_back(ref + ": the reference trims " + formatValue(Value(stats.trim)) +
                           ", the settings say " + formatValue(Value(s.trim)) + " (run --update)");
      continue;
    }
    judgeFile(v, ref, est, mean, var, &stats, s);
  }
  finishVerdict(v, s);
  return v;
}

std::vector<std::string> writeFailureImages(const Estimates& rendered, const Verdict& v,
                                            const std::string& refDir, const std::string& dir,
                                            double zLimit) {
  std::vector<std::string> written;
  std::map<std::string, std::pair<io::Image, io::Image>> refs;
  for (const auto& l : v.layers) {
    if (l.pass) continue;
    const std::string stem = fs::path(l.file).stem().string();
    if (!refs.count(l.file)) {
      const std::string base = (fs::path(refDir) / stem).string();
      refs[l.file] = {io::readImage(base + ".exr"), io::readImage(base + ".var.exr")};
    }
    const auto& [mean, var] = refs[l.file];
    std::vector<const io::Image*> est;
    for (const auto& e : rendered) est.push_back(&e.at(l.file));
    const io::Image a = averageOf(est);
    const int m = std::max(1, v.estimates);
    const std::string z = (fs::path(dir) / (stem + "." + l.layer + ".z.png")).string();
    io::writeImage(z, stats::zMapImage(a, mean, var, m, l.layer, zLimit, int(est.size())));
    double scale = 1;
    const std::string d = (fs::path(dir) / (stem + "." + l.layer + ".diff.png")).string();
    io::writeImage(d, io::differenceImage(a, mean, &scale, l.layer));
    written.push_back(z);
    written.push_back(d);
  }
  return written;
}

}  // namespace strata::app
