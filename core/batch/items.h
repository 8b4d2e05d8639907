#pragma once
// A jobs file expanded into items, deterministically: graphs in file order, then the product of
// the sweeps (the first key slowest, the last fastest), then the turntable's views. An item's
// name, seed and outputs come from its values, never from its position, so inserting a sweep
// value renames nothing else and an item renders the same in whichever shard it falls.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "batch/jobs_file.h"

namespace strata::batch {

struct Item {
  size_t index = 0;    // position in the expansion (for listing and sharding only)
  std::string name;    // the graph entry's name + suffix
  std::string suffix;  // added to each output file's stem: "_gain-0.5_0007", "" when none
  std::string folder;  // relative outputs go below it: the graph entry's explicit name, or ""
  size_t graph = 0;    // into JobsFile::graphs
  // Graph targets in the order they apply: the jobs file's `set`, the graph's, the sweeps'.
  std::vector<Setting> sets;
  std::string size;  // "WxH"; "" keeps each Camera's own
  SourceLoc sizeLoc;
  uint32_t seed = 1;
  int passes = 1;  // progressive accumulation passes
  // Turntable: view `view` of `views`, the camera turned by view·degrees/views from where the
  // graph puts it. view < 0: no turntable.
  int view = -1;
  int views = 0;
  double degrees = 360;
  std::string camera;
  SourceLoc turntableLoc;
  // Shot: the frame of the graph's animation this item renders (its tracks applied, its files
  // numbered, its seed anim::frameSeed(seed, frame)); `shot` false: a still.
  bool shot = false;
  int64_t frame = 0;
  SourceLoc shotLoc;
  // Reuse along the shot, as planned from the jobs file's `shot:` and the graph's `reuse:`:
  // passes of history (0: every frame on its own), the frames a run renders first as history,
  // and the shot's step (the frame before this one in the run is frame − step).
  int reuse = 0;
  int64_t warmup = 0;
  int64_t step = 1;
};

// The most items one jobs file may expand into (a turntable of 1000 views over a 100-value
// sweep of 10 graphs is 10^6).
constexpr size_t kMaxItems = 1000000;

// More than kMaxItems is an error that shows the product, before anything is allocated.
// Two items with one name is an error (it would be one set of files); so is nothing to render.
// With a shot, `frames[g]` are the frames graph g renders (anim::shotFrames of its animation),
// the fastest-varying part of the expansion: a shard gets a contiguous run of frames.
std::vector<Item> expandJobs(const JobsFile& jobs, Diagnostics& diags,
                             const std::vector<std::vector<int64_t>>& frames = {});

// `--shard K/N`: task K (0-based) of N.
struct Shard {
  int index = 0;
  int count = 1;
};
std::string parseShard(const std::string& text, Shard& out);  // "" or what is wrong

// The items a shard renders: a contiguous run [first, last), so a task gets neighbours (one
// graph, the fast-varying sweep values) and reuses the executor's cache across them. Shards
// differ in size by at most one item; with more shards than items, some are empty.
struct Range {
  size_t first = 0, last = 0;
};
Range shardRange(size_t items, Shard shard);
// Which shard of `count` renders item `index` of `items`.
int shardOf(size_t index, size_t items, int count);

}  // namespace strata::batch
