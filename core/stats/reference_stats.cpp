#include "stats/golden_stats.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "io/image_compare.h"
#include "stats/student_t.h"

namespace strata::stats {

namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Plain YAML scalars only: letters, digits and a few safe marks stay bare, anything else
// is double-quoted.
std::string scalar(const std::string& s) {
  const bool bare = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
           c == '/';
  });
  if (bare) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

std::string statsPathFor(const std::string& exr) {
  std::string base = exr;
  for (const char* ext : {".var.exr", ".exr"})
    if (base.size() > std::strlen(ext) && base.ends_with(ext)) {
      base.resize(base.size() - std::strlen(ext));
      break;
    }
  return base + ".stats.yaml";
}

std::string formatReferenceStats(const ReferenceStats& s) {
  std::ostringstream o;
  o << "# Per-estimate layer statistics of a statistical golden reference (strata reference):\n"
       "# for each layer, each estimate's mean and trimmed mean over the layer's covered pixels,\n"
       "# per channel. strata compare --variance and strata test take the layer-mean tests'\n"
       "# variance from their spread.\n";
  o << "strata_reference_stats: 1\n";
  o << "estimates: " << s.estimates << "\n";
  o << "size: [" << s.width << ", " << s.height << "]\n";
  if (!s.info.empty()) {
    o << "info:\n";
    for (const auto& [k, v] : s.info) o << "  " << scalar(k) << ": " << scalar(v) << "\n";
  }
  o << "trim: " << num(s.trim) << "\n";
  o << "layers:\n";
  auto rows = [&](const char* key, const std::vector<std::vector<double>>& v) {
    o << "    " << key << ":\n";
    for (const auto& e : v) {
      o << "      - [";
      for (size_t c = 0; c < e.size(); ++c) o << (c ? ", " : "") << num(e[c]);
      o << "]\n";
    }
  };
  for (const auto& l : s.layers) {
    o << "  - layer: " << scalar(l.layer) << "\n    channels: [";
    for (size_t c = 0; c < l.channels.size(); ++c) o << (c ? ", " : "") << scalar(l.channels[c]);
    o << "]\n    covered: " << l.covered << "\n";
    rows("mean", l.mean);
    rows("trimmed", l.trimmed);
  }
  return o.str();
}

ReferenceStats parseReferenceStats(const std::string& text, const std::string& label) {
  ReferenceStats s;
  auto fail = [&](const YAML::Node& n, const std::string& what) -> Error {
    // Appended, not summed: GCC 12 warns falsely (-Wrestrict) on `"..." + std::string&&` once
    // this lambda is inlined.
    const auto m = n.Mark();
    std::string where = label;
    if (m.line >= 0)
      where.append(":")
          .append(std::to_string(m.line + 1))
          .append(":")
          .append(std::to_string(m.column + 1));
    return Error(where.append(": ").append(what));
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(label + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  try {
    if (!root.IsMap() || !root["strata_reference_stats"])
      throw fail(root, "not a reference stats file (no 'strata_reference_stats: 1')");
    if (root["strata_reference_stats"].as<int>() != 1)
      throw fail(root["strata_reference_stats"], "unknown stats version (this strata reads 1)");
    s.estimates = root["estimates"].as<int>();
    const YAML::Node size = root["size"];
    if (!size.IsSequence() || size.size() != 2) throw fail(size, "'size' is [width, height]");
    s.width = size[0].as<int>();
    s.height = size[1].as<int>();
    if (const YAML::Node info = root["info"])
      for (const auto& kv : info) s.info[kv.first.as<std::string>()] = kv.second.as<std::string>();
    if (root["trim"]) s.trim = root["trim"].as<double>();
    if (!(s.trim >= 0 && s.trim < 0.5)) throw fail(root["trim"], "'trim' must be in [0, 0.5)");
    for (const auto& ln : root["layers"]) {
      LayerMeans l;
      l.layer = ln["layer"].as<std::string>();
      l.channels = ln["channels"].as<std::vector<std::string>>();
      l.covered = ln["covered"].as<int64_t>();
      for (const char* key : {"mean", "trimmed"}) {
        auto& rows = std::string(key) == "mean" ? l.mean : l.trimmed;
        for (const auto& e : ln[key]) {
          auto row = e.as<std::vector<double>>();
          if (row.size() != l.channels.size())
            throw fail(e, "layer '" + l.layer + "': " + std::to_string(row.size()) +
                              " values for " + std::to_string(l.channels.size()) + " channels");
          rows.push_back(std::move(row));
        }
        if (int(rows.size()) != s.estimates)
          throw fail(ln, "layer '" + l.layer + "' has " + std::to_string(rows.size()) + " " + key +
                             " rows, the header says " + std::to_string(s.estimates) +
                             " estimates");
      }
      s.layers.push_back(std::move(l));
    }
  } catch (const YAML::Exception& e) {
    throw Error(label + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (s.estimates < 2) throw Error(label + ": a reference needs at least 2 estimates");
  return s;
}

ReferenceStats readReferenceStats(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (a reference's per-estimate layer means)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseReferenceStats(ss.str(), path);
}

void writeReferenceStats(const std::string& path, const ReferenceStats& s) {
  writeTextAtomically(path, formatReferenceStats(s));
}

}  // namespace strata::stats
