// Golden test settings files (NAME.golden.yaml): read strictly, every error at its line.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "base/error.h"
#include "measure/golden.h"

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
    "passes",      "trim",  "seed",         "reference_seed", "false_alarm",
    "power",       "z",     "max_outliers", "perturbations",  "shot_frame"};
const std::vector<std::string> kPerturbationKeys = {"name", "set", "fails", "quick"};
// What `passes` was called before shots existed; still read, never listed as valid.
const char* const kOldPasses = "frames";

void checkKeys(const std::string& file, const YAML::Node& map,
               const std::vector<std::string>& valid, const std::string& what,
               const std::string& old = "") {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(valid.begin(), valid.end(), k) == valid.end() && k != old) {
      std::string list;
      for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
      throw Error(where(file, kv.first.Mark()) + ": unknown key '" + k + "' in " + what +
                  " (valid: " + list + ")");
    }
  }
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
    << "passes: " << d.passes << "              # progressive accumulation passes per estimate\n"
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
  checkKeys(path, root, kSettingsKeys, "a golden test's settings", kOldPasses);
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
  integer("passes", 1, 1000000, s.passes);
  if (root[kOldPasses]) {
    YAML::Mark at = root[kOldPasses].Mark();
    for (const auto& kv : root)
      if (kv.first.as<std::string>() == kOldPasses) at = kv.first.Mark();
    if (root["passes"])
      throw Error(where(path, at) +
                  ": 'frames' is the old name of 'passes', which is given too: keep 'passes'");
    integer(kOldPasses, 1, 1000000, s.passes);
    s.notes.push_back(where(path, at) +
                      ": note: 'frames' is now 'passes' (progressive accumulation passes per "
                      "estimate); 'frames' still works");
  }
  integer("seed", 0, 2147483647, s.seed);
  integer("reference_seed", 0, 2147483647, s.referenceSeed);
  if (root["shot_frame"]) {
    int64_t frame = 0;
    integer("shot_frame", -1000000000, 1000000000, frame);
    s.shotFrame = frame;
  }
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

}  // namespace strata::app
