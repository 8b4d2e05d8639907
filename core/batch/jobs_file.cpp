#include "batch/jobs_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "batch/jobs_settings.h"
#include "graph/graph_yaml_values.h"

namespace strata::batch {

namespace {

using settings::toDouble;
using settings::toInt;

std::string canonicalLabel(const YAML::Node& n) {
  if (n.IsScalar()) {
    double d;
    if (toDouble(n.Scalar(), d)) {
      char buf[64];
      auto r = std::to_chars(buf, buf + sizeof buf, d);
      return std::string(buf, r.ptr);
    }
    return n.Scalar();
  }
  std::string s;
  for (const auto& item : n) s += (s.empty() ? "" : "+") + canonicalLabel(item);
  return s;
}

bool hasMap(const YAML::Node& n) {
  if (n.IsMap()) return true;
  if (n.IsSequence())
    for (const auto& item : n)
      if (hasMap(item)) return true;
  return false;
}

struct Parser {
  const std::string& file;
  Diagnostics& diags;

  void error(const YAML::Node& at, const std::string& message) {
    diags.error(locOf(at, file), "", message);
  }

  // Keys of a map, each once: yaml-cpp keeps a repeated key silently, and the second value
  // would be ignored just as silently.
  template <typename F>
  void forEachKey(const YAML::Node& map, const std::vector<std::string>& allowed,
                  const std::string& what, F&& f) {
    std::vector<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) {
        error(kv.first, what + ": a key must be a name, got " + describe(kv.first));
        continue;
      }
      const std::string key = kv.first.Scalar();
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        error(kv.first, "key '" + key + "' is given twice");
        continue;
      }
      seen.push_back(key);
      // An old name is allowed where its name now is, but never suggested.
      const auto known = [&](const std::string& k) {
        return std::find(allowed.begin(), allowed.end(), k) != allowed.end();
      };
      if (!allowed.empty() && !known(key) && !known(settings::currentName(key))) {
        error(kv.first,
              "unknown key '" + key + "' in " + what + settings::suggestKey(key, allowed));
        continue;
      }
      f(key, kv.first, kv.second);
    }
  }

  bool value(const YAML::Node& n, const std::string& key, JobValue& out) {
    if (!n.IsDefined() || n.IsNull() || hasMap(n)) {
      error(n, "'" + key + "' takes a value (a number, a name or a list), got " + describe(n));
      return false;
    }
    YAML::Emitter e;
    e << YAML::Flow << n;
    out.yaml = e.c_str();
    out.label = nameSafe(canonicalLabel(n));
    out.loc = locOf(n, file);
    return true;
  }

  static bool isGraphTarget(const std::string& key) {
    return key.find_first_of(".[") != std::string::npos && key.front() != '.' && key.front() != '[';
  }

  void sets(const YAML::Node& n, std::vector<Setting>& out) {
    if (!n.IsMap()) {
      error(n, "'set' is a map of node.param (or node.input[source].attr) to a value, got " +
                   describe(n));
      return;
    }
    forEachKey(n, {}, "set", [&](const std::string& key, const YAML::Node& k, const YAML::Node& v) {
      if (!isGraphTarget(key)) {
        error(k, "'" + key + "' is not node.param" +
                     (settings::isItemSetting(key)
                          ? std::string(": '" + key + "' is a top-level key of the jobs file")
                          : std::string(" (or node.input[source].attr)")));
        return;
      }
      Setting s{key, {}, locOf(k, file)};
      if (value(v, key, s.value)) out.push_back(std::move(s));
    });
  }

  bool size(const YAML::Node& n, std::string& out) {
    return settings::readSize(n, file, diags, out);
  }
  bool seed(const YAML::Node& n, uint32_t& out) { return settings::readSeed(n, file, diags, out); }
  bool passes(const YAML::Node& n, int& out) { return settings::readPasses(n, file, diags, out); }

  void graphs(const YAML::Node& n, JobsFile& jobs) {
    if (!n.IsSequence()) {
      error(n, "'graphs' is a list of graph files, got " + describe(n));
      return;
    }
    if (n.size() == 0) error(n, "'graphs' is empty: name at least one graph file");
    for (const auto& item : n) {
      GraphEntry g;
      g.loc = locOf(item, file);
      if (item.IsScalar()) {
        g.path = item.Scalar();
      } else if (item.IsMap()) {
        forEachKey(item, {"path", "name", "set"}, "a graph entry",
                   [&](const std::string& key, const YAML::Node&, const YAML::Node& v) {
                     if (key == "set")
                       sets(v, g.sets);
                     else if (!v.IsScalar() || v.Scalar().empty())
                       error(v, "'" + key + "' expects a name, got " + describe(v));
                     else
                       (key == "path" ? g.path : g.name) = v.Scalar();
                   });
        if (!item["path"]) {
          error(item, "a graph entry needs 'path: file.yaml'");
          continue;
        }
      } else {
        error(item, "a graph is a file name or {path, name, set}, got " + describe(item));
        continue;
      }
      if (g.path.empty()) continue;
      g.named = !g.name.empty();
      if (g.name.empty()) g.name = std::filesystem::path(g.path).stem().string();
      g.name = nameSafe(g.name);
      jobs.graphs.push_back(std::move(g));
    }
  }

  void sweeps(const YAML::Node& n, JobsFile& jobs) {
    if (!n.IsMap()) {
      error(n, "'vary' is a map of node.param (or size, seed, passes) to a list of values, got " +
                   describe(n));
      return;
    }
    forEachKey(
        n, {}, "vary", [&](const std::string& key, const YAML::Node& k, const YAML::Node& v) {
          Sweep s;
          s.key = settings::currentName(key);  // an old `frames` sweep is the `passes` one
          s.loc = locOf(k, file);
          const bool special = settings::isItemSetting(key);
          if (!special && !isGraphTarget(key)) {
            error(k, "cannot vary '" + key +
                         "': write node.param, node.input[source].attr, size, seed or passes");
            return;
          }
          if (!settings::acceptOldName(n, key, k, " in 'vary'", file, diags, jobs.warnings)) return;
          YAML::Node list = v;
          if (v.IsMap()) {
            forEachKey(v, {"values", "label"}, "a sweep",
                       [&](const std::string& sub, const YAML::Node&, const YAML::Node& x) {
                         if (sub == "label") {
                           if (!x.IsScalar() || x.Scalar().empty())
                             error(x, "'label' expects a name, got " + describe(x));
                           else
                             s.label = nameSafe(x.Scalar());
                         }
                       });
            // reset, not assignment: a YAML::Node assigned to takes the other's content into
            // the node it refers to (here the sweep's own map), and a missing key's node cannot
            // be assigned at all (yaml-cpp throws InvalidNode: found by fuzz_jobs).
            const YAML::Node values = v["values"];
            if (!values) {
              error(v, "the sweep over '" + key + "' needs 'values: [...]'");
              return;
            }
            list.reset(values);
          }
          if (!list.IsSequence()) {
            error(list,
                  "the sweep over '" + key + "' expects a list of values, got " + describe(list));
            return;
          }
          if (list.size() == 0) {
            error(list,
                  "the sweep over '" + key +
                      "' has no values, so the product of the sweeps is empty: nothing to render");
            return;
          }
          for (const auto& item : list) {
            JobValue jv;
            if (special) {
              // Checked here, and written the one way, so [64, 64] and 64x64 name the same item.
              std::string text;
              uint32_t sd;
              int fr;
              if (s.key == "size" && !size(item, text)) continue;
              if (s.key == "seed" && seed(item, sd)) text = std::to_string(sd);
              if (s.key == "passes" && passes(item, fr)) text = std::to_string(fr);
              if (text.empty()) continue;
              jv = {text, text, locOf(item, file)};
            } else if (!value(item, key, jv)) {
              continue;
            }
            const bool repeated =
                std::any_of(s.values.begin(), s.values.end(),
                            [&](const JobValue& o) { return o.label == jv.label; });
            if (repeated) {
              error(item, "the sweep over '" + key + "' has the value " + jv.label + " twice");
              continue;
            }
            s.values.push_back(std::move(jv));
          }
          if (s.values.size() == list.size()) jobs.sweeps.push_back(std::move(s));
        });
  }

  void turntable(const YAML::Node& n, Turntable& t) {
    t.loc = locOf(n, file);
    int64_t views = 0;
    auto viewsOf = [&](const YAML::Node& v) {
      if (toInt(v, views) && views >= 1 && views <= 1000000) return true;
      error(v, "turntable 'views' expects an integer 1..1000000, got " + describe(v));
      return false;
    };
    if (n.IsScalar()) {
      if (viewsOf(n)) t.views = int(views);
      return;
    }
    if (!n.IsMap()) {
      error(n, "'turntable' is {views: N, degrees: 360, camera: id} or a number of views, got " +
                   describe(n));
      return;
    }
    forEachKey(n, {"views", "degrees", "camera"}, "turntable",
               [&](const std::string& key, const YAML::Node&, const YAML::Node& v) {
                 if (key == "views") {
                   if (viewsOf(v)) t.views = int(views);
                 } else if (key == "degrees") {
                   if (!v.IsScalar() || !toDouble(v.Scalar(), t.degrees) || t.degrees == 0 ||
                       std::fabs(t.degrees) > 3600)
                     error(v, "turntable 'degrees' expects a number, not 0, within ±3600, got " +
                                  describe(v));
                 } else if (!v.IsScalar() || v.Scalar().empty()) {
                   error(v, "turntable 'camera' expects a node id, got " + describe(v));
                 } else {
                   t.camera = v.Scalar();
                 }
               });
    if (!n["views"]) error(n, "turntable needs 'views: N' (the number of camera positions)");
  }

  // shot: true | "A-B" | A | {range: A-B, step: N, reuse: N, warmup: K}: every graph's
  // animation, frame by frame.
  void shot(const YAML::Node& n, Shot& s) {
    s.loc = locOf(n, file);
    bool on = false;
    if (n.IsScalar() && YAML::convert<bool>::decode(n, on)) {
      s.on = on;
      return;
    }
    const std::string form =
        "'shot' is true (every frame of each graph's animation), a range \"A-B\" or a frame, "
        "or {range: A-B, step: N, reuse: N, warmup: K}";
    if (n.IsScalar() && !n.Scalar().empty()) {
      s.on = true;
      s.range = n.Scalar();
      return;
    }
    if (!n.IsMap()) {
      error(n, form + ", got " + describe(n));
      return;
    }
    s.on = true;
    forEachKey(n, {"range", "step", "reuse", "warmup"}, "shot",
               [&](const std::string& key, const YAML::Node&, const YAML::Node& v) {
                 int64_t x = 0;
                 if (key == "range") {
                   if (!v.IsScalar() || v.Scalar().empty())
                     error(v, "shot 'range' is \"A-B\" or one frame, got " + describe(v));
                   else
                     s.range = v.Scalar();
                 } else if (key == "step") {
                   if (!toInt(v, s.step) || s.step < 1 || s.step > 1000000)
                     error(v, "shot 'step' expects an integer 1..1000000, got " + describe(v));
                 } else if (key == "reuse") {
                   if (!toInt(v, x) || x < 0 || x > (1 << 20))
                     error(v,
                           "shot 'reuse' expects an integer 0..1048576 (passes of history "
                           "carried from frame to frame, 0: none), got " +
                               describe(v));
                   else
                     s.reuse = int(x);
                 } else if (!toInt(v, x) || x < 0 || x > 1000000) {
                   error(v,
                         "shot 'warmup' expects an integer 0..1000000 (frames a shard renders "
                         "before its run as history), got " +
                             describe(v));
                 } else {
                   s.warmup = x;
                 }
               });
  }

  JobsFile parse(const std::string& text) {
    JobsFile jobs;
    jobs.file = file;
    jobs.name = std::filesystem::path(file).stem().string();
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      // The likeliest cause here: a layer target in a flow map, where [ ] are YAML's own.
      size_t at = 0;
      for (int l = 0; l < e.mark.line; ++l) {
        const size_t nl = text.find('\n', at);
        if (nl == std::string::npos) {
          at = text.size();
          break;
        }
        at = nl + 1;
      }
      const std::string line = text.substr(at, text.find('\n', at) - at);
      const bool bracketInBraces =
          line.find('{') != std::string::npos && line.find('[') > line.find('{') &&
          line.find('[') != std::string::npos && line.find('.') < line.find('[');
      diags.error({file, e.mark.line + 1, e.mark.column + 1}, "",
                  "malformed YAML: " + e.msg +
                      (bracketInBraces ? std::string(" (inside { }, a key with [ ] needs quotes: "
                                                     "{\"comp.layers[src.port].gain\": 1})")
                                       : std::string()));
      return jobs;
    }
    if (!root.IsMap()) {
      diags.error({file, 1, 1}, "", "a jobs file is a YAML map starting with 'strata-jobs: 1'");
      return jobs;
    }
    if (root["nodes"] && root["strata"]) {
      diags.error({file, 1, 1}, "",
                  "this is a graph file, not a jobs file (a jobs file starts with 'strata-jobs: " +
                      std::to_string(kJobsFormatVersion) + "' and lists graphs)");
      return jobs;
    }
    const YAML::Node ver = root["strata-jobs"];
    int64_t version = 0;
    if (!ver || !toInt(ver, version))
      diags.error({file, 1, 1}, "",
                  "missing format version: the file must start with 'strata-jobs: " +
                      std::to_string(kJobsFormatVersion) + "'");
    else if (version != kJobsFormatVersion)
      error(ver, "jobs format version " + std::to_string(version) +
                     " is not supported (this strata reads version " +
                     std::to_string(kJobsFormatVersion) + ")");
    const std::vector<std::string> keys{"strata-jobs", "name", "output", "graphs",    "set", "size",
                                        "passes",      "seed", "vary",   "turntable", "shot"};
    forEachKey(root, keys, "the jobs file",
               [&](const std::string& key, const YAML::Node& k, const YAML::Node& v) {
                 if (key == "name" || key == "output") {
                   if (!v.IsScalar() || v.Scalar().empty()) {
                     error(v, "'" + key + "' expects a name, got " + describe(v));
                   } else if (key == "name") {
                     jobs.name = nameSafe(v.Scalar());
                   } else {
                     jobs.output = v.Scalar();
                     jobs.outputLoc = locOf(v, file);
                   }
                 } else if (key == "graphs") {
                   graphs(v, jobs);
                 } else if (key == "set") {
                   sets(v, jobs.sets);
                 } else if (key == "size") {
                   jobs.sizeLoc = locOf(v, file);
                   size(v, jobs.size);
                 } else if (settings::currentName(key) == "passes") {  // or `frames`, its old name
                   if (settings::acceptOldName(root, key, k, "", file, diags, jobs.warnings))
                     passes(v, jobs.passes);
                 } else if (key == "seed") {
                   if (v.IsScalar() && v.Scalar() == "per-item")
                     jobs.seedPerItem = true;
                   else
                     seed(v, jobs.seed);
                 } else if (key == "vary") {
                   sweeps(v, jobs);
                 } else if (key == "turntable") {
                   turntable(v, jobs.turntable);
                 } else if (key == "shot") {
                   shot(v, jobs.shot);
                 }
               });
    if (!root["graphs"])
      diags.error({file, 1, 1}, "", "missing 'graphs': the graph files to render");
    if (jobs.shot.on && jobs.turntable.views > 0)
      diags.error(jobs.shot.loc, "",
                  "a jobs file renders a shot or a turntable, not both (a shot moves its camera "
                  "with its own tracks: key a cam.pose or cam.azimuth track)");
    // A value that is both fixed and varied means one of them is a mistake.
    for (const auto& s : jobs.sweeps) {
      const bool setToo = std::any_of(jobs.sets.begin(), jobs.sets.end(),
                                      [&](const Setting& x) { return x.target == s.key; });
      const bool topToo = (s.key == "size" && root["size"]) || (s.key == "seed" && root["seed"]) ||
                          (s.key == "passes" && (root["passes"] || root["frames"]));
      if (setToo || topToo)
        diags.error(s.loc, "", "'" + s.key + "' is both set and varied: keep one");
      for (const auto& g : jobs.graphs)
        for (const auto& x : g.sets)
          if (x.target == s.key)
            diags.error(x.loc, "",
                        "'" + s.key + "' is set for " + g.name + " and varied: keep one");
    }
    labelSweeps(jobs, diags);
    return jobs;
  }
};

}  // namespace

JobsFile parseJobs(const std::string& text, const std::string& file, Diagnostics& diags) {
  Parser p{file, diags};
  return p.parse(text);
}

}  // namespace strata::batch
