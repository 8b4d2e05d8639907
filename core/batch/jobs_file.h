#pragma once
// Jobs files: what `strata batch` renders. YAML, versioned like graphs (`strata-jobs: 1`), with
// the same file:line:col errors. The parser is a pure function of the text and the file's name
// (no GL, no file system), so it can be fuzzed and tested on strings.
//
//   strata-jobs: 1
//   graphs: [../graphs/head.yaml, {path: g.yaml, name: g-hq, set: {beauty.diffuse_samples: 64}}]
//   set: {cam.elevation: 10}           # overrides for every graph
//   size: 256x256                      # every Camera
//   passes: 8                          # progressive accumulation passes per item
//   seed: 1                            # or per-item
//   vary:                              # sweeps; several keys give their product
//     comp.layers[beauty.specular].gain: [0, 0.5, 1]
//     surf.kd: {values: [0.7, 0.85], label: kd}
//   turntable: {views: 36, degrees: 360, camera: cam}
//   shot: {range: 1-48, step: 1}       # or `shot: true`: each graph's animation, by frames;
//                                      # also reuse: N, warmup: K (the graph's `reuse:`)
//
// `passes` was `frames` before shots existed (a shot's frames are another thing): `frames` is
// still read, top level and in `vary`, as `passes`, with a warning.
#include <cstdint>
#include <string>
#include <vector>

#include "graph/diagnostics.h"

namespace strata::batch {

constexpr int kJobsFormatVersion = 1;

// A value as written: YAML text for the graph's own parser (which knows its type), and a short
// canonical text for item names ("0.50" and "0.5" name the same item).
struct JobValue {
  std::string yaml;   // "0.5", "[1, 0.5, 0.5]", "multiply"
  std::string label;  // "0.5", "1+0.5+0.5", "multiply"
  SourceLoc loc;
};

// One override: a graph target (node.param, node.input.N.attr, node.input[src].attr) or one of
// the item settings `size`, `seed`, `passes`.
struct Setting {
  std::string target;
  JobValue value;
  SourceLoc loc;  // of the key
};

struct Sweep {
  std::string key;
  std::string label;  // in item names: `label:`, else the shortest suffix of the key that is unique
  std::vector<JobValue> values;
  SourceLoc loc;
};

struct GraphEntry {
  std::string path;  // as written, relative to the jobs file
  std::string name;  // prefix of its items' names: `name:`, else the file's stem
  // Named explicitly: its items' files go to a folder of that name in the output folder, so one
  // graph can be listed twice with different settings.
  bool named = false;
  std::vector<Setting> sets;
  SourceLoc loc;
};

struct Turntable {
  int views = 0;  // 0: no turntable
  double degrees = 360;
  std::string camera;  // "": the graph's only Camera
  SourceLoc loc;
};

// Each graph's shot (its `animation:` section), one item per frame: the whole shot or a range.
struct Shot {
  bool on = false;
  std::string range;  // "A-B" or "A"; "": the animation's frames
  int64_t step = 1;
  // Reuse along the shot (each graph's `animation: reuse:` unless given): passes of history
  // carried from frame to frame (0: every frame on its own), and frames a shard renders before
  // its run, unwritten, as its history. -1: the graph's.
  int reuse = -1;
  int64_t warmup = -1;
  SourceLoc loc;
};

struct JobsFile {
  std::string file;
  std::string name;    // `name:`, else the file's stem: names the batch folder
  std::string output;  // `output:` as written ("" when absent)
  SourceLoc outputLoc;
  std::vector<GraphEntry> graphs;
  std::vector<Setting> sets;  // graph targets only
  std::string size;           // "WxH", "" = each graph's own
  SourceLoc sizeLoc;
  uint32_t seed = 1;
  bool seedPerItem = false;   // `seed: per-item`: from each item's values, never its position
  int passes = 1;             // progressive accumulation passes per item
  std::vector<Sweep> sweeps;  // in file order; the last varies fastest (an old `frames` sweep
                              // is keyed `passes`)
  Turntable turntable;
  Shot shot;
  // What is read but spelt the old way: printed as file:line:col: warning: ..., never a failure.
  std::vector<Diagnostic> warnings;
};

// Each sweep's label in item names where the file gives none: the shortest tail of its key
// that no other sweep's has; two sweeps with one label are an error.
void labelSweeps(JobsFile& jobs, Diagnostics& diags);

// Every problem goes to `diags` (warnings to JobsFile::warnings); what could be read is
// returned.
JobsFile parseJobs(const std::string& text, const std::string& file, Diagnostics& diags);

// A value as a file name's part: letters, digits and . + - as they are, anything else '_'; a
// long value keeps its start and a hash of the whole.
std::string nameSafe(const std::string& s);

// `WxH` with 1..16384 each; false when it is not.
bool parseSize(const std::string& text, int& width, int& height);

}  // namespace strata::batch
