#include "batch/items.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>

namespace strata::batch {

namespace {

uint32_t seedFrom(const std::string& values) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : values) h = (h ^ c) * 1099511628211ULL;
  return uint32_t(h ^ (h >> 32));
}

std::string padded(int view, int views) {
  std::string s = std::to_string(view);
  const size_t width = std::max<size_t>(4, std::to_string(views - 1).size());
  return std::string(width - std::min(width, s.size()), '0') + s;
}

// A frame number as file names carry it (anim::framePath): four digits at least.
std::string framed(int64_t frame) {
  std::string s = std::to_string(frame < 0 ? -frame : frame);
  if (s.size() < 4) s.insert(0, 4 - s.size(), '0');
  if (frame < 0) s.insert(0, 1, '-');  // inserted: GCC 12 warns falsely on "-" + string&&
  return s;
}

std::string fmtCount(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, n < 1e15 ? "%.0f" : "%.3g", n);
  return buf;
}

}  // namespace

std::vector<Item> expandJobs(const JobsFile& jobs, Diagnostics& diags,
                             const std::vector<std::vector<int64_t>>& frames) {
  std::vector<Item> items;
  const size_t views = jobs.turntable.views > 0 ? size_t(jobs.turntable.views) : 0;
  size_t mostFrames = 1;
  if (jobs.shot.on)
    for (const auto& f : frames) mostFrames = std::max(mostFrames, f.size());
  // Counted before anything is made: a product of sweeps can name more items than memory holds
  // (five sweeps of 100 values are 10^10), and a batch is planned whole before it renders.
  double count = double(jobs.graphs.size()) * double(std::max<size_t>(views, 1));
  std::string product = std::to_string(jobs.graphs.size()) + " graph(s)";
  for (const Sweep& sw : jobs.sweeps) {
    count *= double(sw.values.size());
    product += " x " + std::to_string(sw.values.size()) + " (" + sw.key + ")";
  }
  if (views > 0) product += " x " + std::to_string(views) + " views";
  if (jobs.shot.on) {
    count *= double(mostFrames);
    product += " x " + std::to_string(mostFrames) + " frames";
  }
  if (count > double(kMaxItems)) {
    diags.error({jobs.file, 1, 1}, "",
                "the jobs file expands into " + product + " = " + fmtCount(count) +
                    " items, more than " + std::to_string(kMaxItems) +
                    " a batch plans at once: split it into several jobs files");
    return items;
  }
  for (size_t g = 0; g < jobs.graphs.size(); ++g) {
    const GraphEntry& entry = jobs.graphs[g];
    std::vector<size_t> at(jobs.sweeps.size(), 0);  // an odometer over the sweeps
    for (;;) {
      Item base;
      base.graph = g;
      if (entry.named) base.folder = entry.name;
      base.sets = jobs.sets;
      base.sets.insert(base.sets.end(), entry.sets.begin(), entry.sets.end());
      base.size = jobs.size;
      base.sizeLoc = jobs.sizeLoc;
      base.seed = jobs.seed;
      base.passes = jobs.passes;
      std::string values = entry.path;
      for (size_t s = 0; s < jobs.sweeps.size(); ++s) {
        const Sweep& sw = jobs.sweeps[s];
        const JobValue& v = sw.values[at[s]];
        base.suffix += "_" + sw.label + "-" + v.label;
        values += "|" + sw.key + "=" + v.label;
        if (sw.key == "size") {
          base.size = v.yaml;
          base.sizeLoc = v.loc;
        } else if (sw.key == "seed") {
          std::from_chars(v.yaml.data(), v.yaml.data() + v.yaml.size(), base.seed);
        } else if (sw.key == "passes") {
          std::from_chars(v.yaml.data(), v.yaml.data() + v.yaml.size(), base.passes);
        } else {
          base.sets.push_back({sw.key, v, sw.loc});
        }
      }
      // A shot's frames vary fastest; a still or a turntable has one "frame" per view.
      // (A graph whose frames are unknown, one that did not load, gets none.)
      const std::vector<int64_t> stills{0}, none;
      const std::vector<int64_t>& shotFrames = !jobs.shot.on       ? stills
                                               : g < frames.size() ? frames[g]
                                                                   : none;
      for (size_t v = 0; v < std::max<size_t>(views, 1); ++v)
        for (const int64_t frame : shotFrames) {
          Item it = base;
          if (jobs.shot.on) {
            it.shot = true;
            it.frame = frame;
            it.shotLoc = jobs.shot.loc;
          }
          if (views > 0) {
            it.view = int(v);
            it.views = int(views);
            it.degrees = jobs.turntable.degrees;
            it.camera = jobs.turntable.camera;
            it.turntableLoc = jobs.turntable.loc;
            it.suffix += '_';
            it.suffix += padded(int(v), int(views));
          }
          // A frame's name ends in its number, as its files do: head_kd-0.7.0001.
          it.name = entry.name + it.suffix;
          if (it.shot) it.name.append(".").append(framed(frame));
          // The item's seed from its values; a shot's frames then take anim::frameSeed of it.
          const std::string mine = values + (views > 0 ? "|view=" + std::to_string(v) : "");
          if (jobs.seedPerItem) it.seed = seedFrom(mine);
          it.index = items.size();
          items.push_back(std::move(it));
        }
      size_t s = jobs.sweeps.size();
      while (s > 0 && ++at[s - 1] == jobs.sweeps[s - 1].values.size()) at[--s] = 0;
      if (s == 0) break;
    }
  }
  if (items.empty() && diags.ok())
    diags.error({jobs.file, 1, 1}, "", "the jobs file expands into no items: nothing to render");
  std::map<std::string, size_t> seen;
  for (const auto& it : items) {
    auto [where, fresh] = seen.emplace(it.name, it.index);
    if (!fresh)
      diags.error(jobs.graphs[it.graph].loc, "",
                  "items " + std::to_string(where->second) + " and " + std::to_string(it.index) +
                      " are both named '" + it.name +
                      "': give one of the graph entries its own 'name:'");
  }
  return items;
}

std::string parseShard(const std::string& text, Shard& out) {
  const auto slash = text.find('/');
  int k = -1, n = -1;
  const char* b = text.data();
  const char* e = b + text.size();
  if (slash == std::string::npos || std::from_chars(b, b + slash, k).ptr != b + slash ||
      std::from_chars(b + slash + 1, e, n).ptr != e || slash == 0 || slash + 1 == text.size())
    return "--shard expects K/N (task K of N, K from 0 to N-1), got '" + text + "'";
  if (n < 1) return "--shard " + text + ": N must be at least 1";
  if (k < 0 || k >= n)
    return "--shard " + text + ": K must be from 0 to " + std::to_string(n - 1) +
           " (shards are numbered from 0, like Slurm's array indices)";
  out = {k, n};
  return "";
}

Range shardRange(size_t items, Shard shard) {
  const auto edge = [&](size_t k) { return items * k / size_t(shard.count); };
  return {edge(size_t(shard.index)), edge(size_t(shard.index) + 1)};
}

int shardOf(size_t index, size_t items, int count) {
  for (int k = 0; k < count; ++k) {
    const Range r = shardRange(items, {k, count});
    if (index >= r.first && index < r.last) return k;
  }
  return -1;
}

}  // namespace strata::batch
