#include "golden.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/error.h"
#include "nodes.h"
#include "session.h"

namespace strata::app {

namespace fs = std::filesystem;

namespace {

std::string where(const std::string& file, const YAML::Mark& m) {
  std::string s = file;
  if (m.line >= 0) {
    s += ':';
    s += std::to_string(m.line + 1);
    s += ':';
    s += std::to_string(m.column + 1);
  }
  return s;
}

template <typename T>
T as(const std::string& file, const YAML::Node& n, const std::string& key, const char* what) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(where(file, n.Mark()) + ": '" + key + "' must be " + what);
  }
}

std::vector<std::string> stringList(const std::string& file, const YAML::Node& n,
                                    const std::string& key) {
  if (n.IsScalar()) return {n.as<std::string>()};
  if (!n.IsSequence()) throw Error(where(file, n.Mark()) + ": '" + key + "' is a list of text");
  std::vector<std::string> out;
  for (const auto& e : n) out.push_back(as<std::string>(file, e, key, "text"));
  return out;
}

const std::vector<std::string> kSettingsKeys = {
    "strata_test", "graph", "size",         "estimates",      "test_estimates",
    "frames",      "trim",  "seed",         "reference_seed", "false_alarm",
    "power",       "z",     "max_outliers", "perturbations"};
const std::vector<std::string> kPerturbationKeys = {"name", "set", "fails", "quick"};

void checkKeys(const std::string& file, const YAML::Node& map,
               const std::vector<std::string>& valid, const std::string& what) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(valid.begin(), valid.end(), k) == valid.end()) {
      std::string list;
      for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
      throw Error(where(file, kv.first.Mark()) + ": unknown key '" + k + "' in " + what +
                  " (valid: " + list + ")");
    }
  }
}

std::string pct(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f%%", 100 * x);
  return b;
}

std::string fmt(const char* f, double x) {
  char b[48];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

}  // namespace

std::string settingsPathForGraph(const std::string& graph) {
  const fs::path p(graph);
  return (p.parent_path() / (p.stem().string() + ".golden.yaml")).string();
}

std::string defaultGoldenSettings(const std::string& graphRelative) {
  const GoldenSettings d;
  std::ostringstream o;
  o << "# Golden test (strata test): references in the folder beside this file of the same name,\n"
       "# written by `strata test --update` and reviewed before they are committed.\n"
       "strata_test: 1\n";
  if (!graphRelative.empty()) o << "graph: " << graphRelative << "\n";
  o << "size: " << d.size << "          # every Camera renders at this size\n"
    << "estimates: " << d.estimates << "          # independent estimates in the reference\n"
    << "test_estimates: " << d.testEstimates << "      # independent estimates a run averages\n"
    << "frames: " << d.frames << "              # progressive frames per estimate\n"
    << "seed: " << d.seed << "                # the test estimate's seed\n"
    << "reference_seed: " << d.referenceSeed << "   # the reference's seeds: this and up\n"
    << "false_alarm: " << d.falseAlarm << "    # chance that an unchanged graph fails\n"
    << "power: " << d.power << "             # stated for the smallest detectable bias\n";
  return o.str();
}

GoldenSettings loadGoldenSettings(const std::string& path) {
  GoldenSettings s;
  s.file = path;
  std::string name = fs::path(path).filename().string();
  const std::string suffix = ".golden.yaml";
  if (!name.ends_with(suffix) || name.size() == suffix.size())
    throw Error(path + ": a golden test's settings file is named NAME.golden.yaml");
  s.name = name.substr(0, name.size() - suffix.size());
  const fs::path dir = fs::path(path).parent_path();
  s.referenceDir = (dir / s.name).string();
  s.graph = (dir / (s.name + ".yaml")).string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot open");
  } catch (const YAML::Exception& e) {
    throw Error(where(path, e.mark) + ": " + e.msg);
  }
  if (!root.IsMap() || !root["strata_test"])
    throw Error(path + ": a golden test's settings begin with 'strata_test: 1'");
  checkKeys(path, root, kSettingsKeys, "a golden test's settings");
  if (as<int>(path, root["strata_test"], "strata_test", "1") != 1)
    throw Error(where(path, root["strata_test"].Mark()) +
                ": unknown settings version (this strata reads 1)");
  if (root["graph"])
    s.graph =
        (dir / as<std::string>(path, root["graph"], "graph", "a path")).lexically_normal().string();
  if (root["size"]) s.size = as<std::string>(path, root["size"], "size", "WxH");
  auto integer = [&](const char* key, int lo, int hi, auto& out) {
    if (!root[key]) return;
    const long long v = as<long long>(path, root[key], key, "an integer");
    if (v < lo || v > hi)
      throw Error(where(path, root[key].Mark()) + ": '" + key + "' must be " + std::to_string(lo) +
                  " to " + std::to_string(hi) + ", got " + std::to_string(v));
    out = std::remove_reference_t<decltype(out)>(v);
  };
  auto number = [&](const char* key, double lo, double hi, bool open, double& out) {
    if (!root[key]) return;
    const double v = as<double>(path, root[key], key, "a number");
    if (open ? !(v > lo && v < hi) : !(v >= lo && v <= hi))
      throw Error(where(path, root[key].Mark()) + ": '" + key + "' must be " +
                  (open ? "strictly " : "") + "between " + fmt("%g", lo) + " and " + fmt("%g", hi) +
                  ", got " + fmt("%g", v));
    out = v;
  };
  integer("estimates", 2, 100000, s.estimates);
  integer("test_estimates", 1, 100000, s.testEstimates);
  integer("frames", 1, 1000000, s.frames);
  integer("seed", 0, 2147483647, s.seed);
  integer("reference_seed", 0, 2147483647, s.referenceSeed);
  number("false_alarm", 0, 1, true, s.falseAlarm);
  number("power", 0, 1, true, s.power);
  number("z", 0, 1e6, true, s.z);
  number("max_outliers", 0, 1, false, s.maxOutliers);
  number("trim", 0, 0.49, false, s.trim);
  if (const YAML::Node ps = root["perturbations"]) {
    if (!ps.IsSequence())
      throw Error(where(path, ps.Mark()) + ": 'perturbations' is a list of {name, set, fails}");
    for (const auto& p : ps) {
      if (!p.IsMap())
        throw Error(where(path, p.Mark()) + ": a perturbation is {name, set, fails[, quick]}");
      checkKeys(path, p, kPerturbationKeys, "a perturbation");
      Perturbation v;
      for (const char* k : {"name", "set", "fails"})
        if (!p[k]) throw Error(where(path, p.Mark()) + ": a perturbation needs '" + k + "'");
      v.name = as<std::string>(path, p["name"], "name", "text");
      v.sets = stringList(path, p["set"], "set");
      v.fails = stringList(path, p["fails"], "fails");
      if (p["quick"]) v.quick = as<bool>(path, p["quick"], "quick", "true or false");
      s.perturbations.push_back(std::move(v));
    }
  }
  const uint64_t t0 = s.seed, t1 = t0 + uint64_t(s.testEstimates), r0 = s.referenceSeed,
                 r1 = r0 + uint64_t(s.estimates);
  if (t0 < r1 && r0 < t1)
    throw Error(path + ": the test's seeds " + std::to_string(t0) + " to " +
                std::to_string(t1 - 1) + " overlap the reference's (" + std::to_string(r0) +
                " to " + std::to_string(r1 - 1) + "): the test must be independent of them");
  return s;
}

EstimateRenderer::EstimateRenderer(GpuServices& gpu, std::string outputDir)
    : exec_(gpu, builtinRegistry()), outputDir_(std::move(outputDir)) {}

std::map<std::string, io::Image> EstimateRenderer::render(const Graph& g, uint32_t seed,
                                                          int frames) {
  exec_.setGraph(g);
  RunSettings rs = runSettingsFor(g, seed, outputDir_);
  RunReport last;
  for (int f = 0; f < frames; ++f) {
    rs.frame = f;
    rs.writeOutputs = f + 1 == frames;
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
                                                                       int frames) {
  std::vector<std::map<std::string, io::Image>> out;
  for (int i = 0; i < count; ++i) out.push_back(render(g, seed + uint32_t(i), frames));
  return out;
}

std::map<std::string, io::ReferenceBuilder::Result> buildReference(
    EstimateRenderer& r, const Graph& g, uint32_t seed, int estimates, int frames, double trim,
    const std::string& scratchDir, const std::function<void(int)>& progress) {
  std::map<std::string, io::ReferenceBuilder> builders;
  for (int i = 0; i < estimates; ++i) {
    const auto files = r.render(g, seed + uint32_t(i), frames);
    if (i > 0 && files.size() != builders.size())
      throw Error(g.file + ": estimate " + std::to_string(i + 1) + " wrote other files");
    for (const auto& [name, img] : files) {
      if (i == 0)
        builders.emplace(
            name, io::ReferenceBuilder(trim, (fs::path(scratchDir) / (name + ".spill")).string()));
      const auto b = builders.find(name);
      if (b == builders.end())
        throw Error(g.file + ": estimate " + std::to_string(i + 1) + " wrote other files");
      b->second.add(img, name);
    }
    if (progress) progress(i + 1);
  }
  std::map<std::string, io::ReferenceBuilder::Result> out;
  for (const auto& [name, b] : builders) {
    auto res = b.finish();
    res.stats.info["graph"] = g.name;
    res.stats.info["seed"] = std::to_string(seed);
    res.stats.info["frames"] = std::to_string(frames);
    res.mean.attributes["strata:frames"] = res.variance.attributes["strata:frames"] =
        std::to_string(frames);
    out[name] = std::move(res);
  }
  return out;
}

void writeReference(const std::string& dir, const std::string& file,
                    const io::ReferenceBuilder::Result& r) {
  const std::string stem = fs::path(file).stem().string();
  io::writeImage((fs::path(dir) / file).string(), r.mean);
  io::writeImage((fs::path(dir) / (stem + ".var.exr")).string(), r.variance);
  io::writeReferenceStats((fs::path(dir) / (stem + ".stats.yaml")).string(), r.stats);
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
               const io::Image& mean, const io::Image& var, const io::ReferenceStats* stats,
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
  std::vector<io::MeanTest> tests;
  if (stats) {
    try {
      tests = io::layerMeanTests(est, var, *stats);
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
  std::vector<io::MeanTest> all;
  for (const auto& l : v.layers) all.insert(all.end(), l.means.begin(), l.means.end());
  io::applyMeanBounds(all, s.falseAlarm, s.power);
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
    io::ReferenceStats stats;
    try {
      mean = io::readImage(base + ".exr");
      var = io::readImage(base + ".var.exr");
      stats = io::readReferenceStats(base + ".stats.yaml");
    } catch (const std::exception& e) {
      v.problems.push_back(std::string(e.what()) + " (run `strata test --update " + s.file + "`)");
      continue;
    }
    const auto fr = stats.info.find("frames");
    if (fr != stats.info.end() && fr->second != std::to_string(s.frames)) {
      v.problems.push_back(ref + ": the reference averages " + fr->second +
                           " frames per estimate, the settings say " + std::to_string(s.frames) +
                           " (run --update)");
      continue;
    }
    if (stats.trim != s.trim) {
      v.problems.push_back(ref + ": the reference trims " + fmt("%g", stats.trim) +
                           ", the settings say " + fmt("%g", s.trim) + " (run --update)");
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
    io::writeImage(z, io::zMapImage(a, mean, var, m, l.layer, zLimit, int(est.size())));
    double scale = 1;
    const std::string d = (fs::path(dir) / (stem + "." + l.layer + ".diff.png")).string();
    io::writeImage(d, io::differenceImage(a, mean, &scale, l.layer));
    written.push_back(z);
    written.push_back(d);
  }
  return written;
}

namespace {

std::string shortChannel(const std::string& c) {
  const auto dot = c.rfind('.');
  return dot == std::string::npos ? c : c.substr(dot + 1);
}

std::string detectText(const io::MeanTest& t) {
  return std::isfinite(t.detectableRel) ? fmt("%.2f%%", 100 * t.detectableRel)
                                        : fmt("%.3g abs", t.detectableAbs);
}

}  // namespace

std::string verdictTable(const Verdict& v, const GoldenSettings& s) {
  std::ostringstream o;
  char line[320];
  std::snprintf(line, sizeof line, "  %-14s %-3s %8s %11s | %9s %7s %9s | %9s %7s %9s | %8s\n",
                "layer", "ch", "covered", "ref mean", "mean bias", "t", "detect", "trim bias", "t",
                "detect", "outliers");
  o << line;
  double bound = 0;
  for (const auto& l : v.layers) {
    const std::string outl = fmt("%.2f%%", 100 * l.pixels.outlierFraction);
    const char* mark = l.pass ? "" : "  FAIL";
    std::vector<std::string> chans;
    for (const auto& m : l.means)
      if (std::find(chans.begin(), chans.end(), m.channel) == chans.end())
        chans.push_back(m.channel);
    if (chans.empty()) {
      std::snprintf(line, sizeof line,
                    "  %-14s %-3s %8s %11s | %9s %7s %9s | %9s %7s %9s | %8s%s\n", l.layer.c_str(),
                    "-", "-", "-", "-", "-", "exact", "-", "-", "exact", outl.c_str(), mark);
      o << line;
      continue;
    }
    for (size_t i = 0; i < chans.size(); ++i) {
      const io::MeanTest *mean = nullptr, *trim = nullptr;
      for (const auto& m : l.means)
        if (m.channel == chans[i]) (m.trimmed ? trim : mean) = &m;
      const io::MeanTest& any = mean ? *mean : *trim;
      bound = std::max(bound, any.bound);
      auto cells = [&](const io::MeanTest* t, std::string& bias, std::string& tt, std::string& d) {
        if (!t) {
          bias = tt = d = "-";
        } else if (t->missing) {
          bias = "missing";
          tt = d = "-";
        } else {
          bias = pct(t->relBias());
          tt = fmt("%.2f", t->t) + (t->pass ? " " : "!");
          d = detectText(*t);
        }
      };
      std::string b1, t1, d1, b2, t2, d2;
      cells(mean, b1, t1, d1);
      cells(trim, b2, t2, d2);
      std::snprintf(
          line, sizeof line, "  %-14s %-3s %8lld %11.5g | %9s %7s %9s | %9s %7s %9s | %8s%s\n",
          i == 0 ? l.layer.c_str() : "", shortChannel(chans[i]).c_str(), (long long)any.covered,
          any.refMean, b1.c_str(), t1.c_str(), d1.c_str(), b2.c_str(), t2.c_str(), d2.c_str(),
          i == 0 ? outl.c_str() : "", i == 0 ? mark : "");
      o << line;
    }
  }
  o << "  reference of " << v.estimates << " estimates, " << v.testEstimates
    << " averaged here; a layer-mean test fails (!) beyond |t| " << fmt("%.2f", bound) << " ("
    << fmt("%g", s.falseAlarm) << " false alarms per graph, Bonferroni over its "
    << "mean and trimmed-mean tests); detect: the smallest relative bias found with "
    << "probability " << fmt("%g", s.power) << " (non-central t); trim: " << fmt("%g", 100 * s.trim)
    << "% cut at each end; outliers: values beyond |z| " << fmt("%g", s.z) << " (at most "
    << fmt("%g", 100 * s.maxOutliers) << "%)\n";
  return o.str();
}

std::vector<std::string> failureLines(const Verdict& v, const GoldenSettings& s) {
  std::vector<std::string> out = v.problems;
  for (const auto& l : v.layers) {
    if (l.pass) continue;
    std::string line = l.layer + ":";
    const io::MeanTest* worst = nullptr;
    for (const auto& m : l.means)
      if (!m.pass && (!worst || std::fabs(m.t) > std::fabs(worst->t))) worst = &m;
    if (worst) {
      if (worst->missing)
        line += " channel " + shortChannel(worst->channel) + " missing";
      else
        line += std::string(worst->trimmed ? " trimmed mean " : " mean ") + pct(worst->relBias()) +
                " (" + shortChannel(worst->channel) + ", t " + fmt("%.2f", worst->t) + " beyond ±" +
                fmt("%.2f", worst->bound) + "; detectable " + detectText(*worst) + ")";
    }
    if (!l.pixels.pass)
      line += std::string(worst ? ";" : "") + " " + fmt("%.2f%%", 100 * l.pixels.outlierFraction) +
              " of values beyond |z| " + fmt("%g", s.z) + " (at most " +
              fmt("%g%%", 100 * s.maxOutliers) + ", max |z| " + fmt("%.1f", l.pixels.maxZ) + ")";
    out.push_back(line);
  }
  return out;
}

}  // namespace strata::app
