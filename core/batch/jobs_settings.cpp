#include "batch/jobs_settings.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "batch/jobs_file.h"
#include "graph/graph_yaml_values.h"

namespace strata::batch {

bool parseSize(const std::string& text, int& width, int& height) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  int64_t w = 0, h = 0;
  auto a = std::from_chars(text.data(), text.data() + x, w);
  auto b = std::from_chars(text.data() + x + 1, text.data() + text.size(), h);
  if (a.ec != std::errc() || a.ptr != text.data() + x || b.ec != std::errc() ||
      b.ptr != text.data() + text.size() || w < 1 || h < 1 || w > 16384 || h > 16384)
    return false;
  width = int(w);
  height = int(h);
  return true;
}

namespace settings {

namespace {

struct OldName {
  std::string old, now, meaning;
};
// Only one so far: shots gave "frame" its own meaning.
const std::vector<OldName> kOldNames = {
    {"frames", "passes", "progressive accumulation passes per item"}};

}  // namespace

bool toInt(const YAML::Node& n, int64_t& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool toDouble(const std::string& s, double& out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool readSize(const YAML::Node& n, const std::string& file, Diagnostics& diags, std::string& out) {
  int w = 0, h = 0;
  int64_t a, b;
  if (n.IsScalar() && parseSize(n.Scalar(), w, h)) {
    out = n.Scalar();
    return true;
  }
  if (n.IsSequence() && n.size() == 2 && toInt(n[0], a) && toInt(n[1], b) && a >= 1 && a <= 16384 &&
      b >= 1 && b <= 16384) {
    out = std::to_string(a) + "x" + std::to_string(b);
    return true;
  }
  diags.error(locOf(n, file), "",
              "'size' expects WxH or [W, H] (1..16384 each), got " + describe(n));
  return false;
}

bool readSeed(const YAML::Node& n, const std::string& file, Diagnostics& diags, uint32_t& out) {
  int64_t s;
  if (toInt(n, s) && s >= 0 && s <= 0xffffffffLL) {
    out = uint32_t(s);
    return true;
  }
  diags.error(locOf(n, file), "",
              "'seed' expects an integer 0..4294967295 or per-item, got " + describe(n));
  return false;
}

bool readPasses(const YAML::Node& n, const std::string& file, Diagnostics& diags, int& out) {
  int64_t f;
  if (toInt(n, f) && f >= 1 && f <= 100000000) {
    out = int(f);
    return true;
  }
  diags.error(locOf(n, file), "",
              "'passes' (progressive accumulation passes per item) expects an integer "
              "1..100000000, got " +
                  describe(n));
  return false;
}

const std::vector<std::string>& names() {
  static const std::vector<std::string> n{"size", "seed", "passes"};
  return n;
}

std::string currentName(const std::string& key) {
  for (const auto& o : kOldNames)
    if (key == o.old) return o.now;
  return key;
}

bool isItemSetting(const std::string& key) {
  const auto& n = names();
  return std::find(n.begin(), n.end(), currentName(key)) != n.end();
}

std::string suggestKey(const std::string& key, const std::vector<std::string>& allowed) {
  std::vector<std::string> candidates = allowed;
  for (const auto& o : kOldNames)
    if (std::find(allowed.begin(), allowed.end(), o.now) != allowed.end())
      candidates.push_back(o.old);
  const std::string best = closestMatch(key, candidates);
  if (best.empty() || currentName(best) == best) return suggestion(key, allowed);
  return " \xE2\x80\x94 did you mean '" + currentName(best) + "'?";
}

bool acceptOldName(const YAML::Node& map, const std::string& key, const YAML::Node& keyNode,
                   const std::string& where, const std::string& file, Diagnostics& diags,
                   std::vector<Diagnostic>& warnings) {
  const auto old = std::find_if(kOldNames.begin(), kOldNames.end(),
                                [&](const OldName& o) { return o.old == key; });
  if (old == kOldNames.end()) return true;
  const std::string& now = old->now;
  if (map[now]) {
    diags.error(locOf(keyNode, file), "",
                "'" + key + "' is the old name of '" + now + "', which is given too" + where +
                    ": keep '" + now + "'");
    return false;
  }
  warnings.push_back({locOf(keyNode, file), "",
                      "warning: '" + key + "'" + where + " is now '" + now + "' (" + old->meaning +
                          (where.empty() ? "" : ", and its items' names say " + now) + "); '" +
                          key + "' still works"});
  return true;
}

}  // namespace settings

}  // namespace strata::batch
