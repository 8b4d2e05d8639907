// Jobs files without GL: parsing with file:line:col errors, deterministic expansion, names from
// values, shards, and items applied to real graphs through the graph editor's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "batch/items.h"
#include "batch/jobs_file.h"
#include "batch/plan.h"
#include "graph/graph_yaml.h"
#include "graph/param_view.h"
#include "nodes.h"

using namespace strata;
using namespace strata::batch;

namespace {

JobsFile parseOk(const std::string& text) {
  Diagnostics d;
  JobsFile j = parseJobs(text, "jobs.yaml", d);
  EXPECT_TRUE(d.ok()) << d.str();
  return j;
}

// Every error line, formatted as the user sees it.
std::string errors(const std::string& text) {
  Diagnostics d;
  JobsFile j = parseJobs(text, "jobs.yaml", d);
  if (d.ok()) expandJobs(j, d);
  return d.str();
}

std::vector<Item> expandOk(const std::string& text) {
  Diagnostics d;
  const JobsFile j = parseOk(text);
  auto items = expandJobs(j, d);
  EXPECT_TRUE(d.ok()) << d.str();
  return items;
}

std::vector<std::string> names(const std::vector<Item>& items) {
  std::vector<std::string> n;
  for (const auto& i : items) n.push_back(i.name);
  return n;
}

const char* kSweep =
    "strata-jobs: 1\n"
    "graphs: [g/head.yaml]\n"
    "vary:\n"
    "  surf.kd: [0.7, 0.85]\n"
    "  comp.layers[beauty.specular].gain: [0, 0.5, 1]\n";

}  // namespace

TEST(BatchJobs, ParsesEveryKey) {
  const JobsFile j = parseOk(
      "strata-jobs: 1\n"
      "name: tour\n"
      "output: renders\n"
      "graphs:\n"
      "  - a.yaml\n"
      "  - {path: sub/b.yaml, name: b-hq, set: {beauty.diffuse_samples: 64}}\n"
      "set:\n"
      "  comp.layers[beauty.specular].gain: [1, 0.5, 0.5]\n"
      "size: [64, 32]\n"
      "passes: 8\n"
      "seed: 7\n"
      "vary:\n"
      "  surf.kd: {values: [0.7, 0.85], label: albedo}\n"
      "turntable: {views: 12, degrees: 90, camera: cam}\n");
  EXPECT_EQ(j.name, "tour");
  EXPECT_EQ(j.output, "renders");
  ASSERT_EQ(j.graphs.size(), 2u);
  EXPECT_EQ(j.graphs[0].name, "a");
  EXPECT_EQ(j.graphs[1].name, "b-hq");
  EXPECT_EQ(j.graphs[1].path, "sub/b.yaml");
  ASSERT_EQ(j.graphs[1].sets.size(), 1u);
  EXPECT_EQ(j.graphs[1].sets[0].value.yaml, "64");
  ASSERT_EQ(j.sets.size(), 1u);
  EXPECT_EQ(j.sets[0].target, "comp.layers[beauty.specular].gain");
  EXPECT_EQ(j.sets[0].value.yaml, "[1, 0.5, 0.5]");
  EXPECT_EQ(j.sets[0].loc.line, 8);
  EXPECT_EQ(j.sets[0].loc.column, 3);
  EXPECT_EQ(j.size, "64x32");
  EXPECT_EQ(j.passes, 8);
  EXPECT_TRUE(j.warnings.empty());
  EXPECT_EQ(j.seed, 7u);
  ASSERT_EQ(j.sweeps.size(), 1u);
  EXPECT_EQ(j.sweeps[0].label, "albedo");
  EXPECT_EQ(j.sweeps[0].values.size(), 2u);
  EXPECT_EQ(j.turntable.views, 12);
  EXPECT_EQ(j.turntable.degrees, 90);
  EXPECT_EQ(j.turntable.camera, "cam");
}

TEST(BatchJobs, BadInputIsAnErrorAtItsLineAndColumn) {
  const std::string head = "strata-jobs: 1\ngraphs: [a.yaml]\n";
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {head + "vary:\n  surf.kd: []\n",
       "jobs.yaml:4:12: the sweep over 'surf.kd' has no values, so the product of the sweeps is "
       "empty: nothing to render"},
      // A sweep map without 'values' (a misspelt key): errors, not yaml-cpp's InvalidNode thrown
      // out of the parser (found by fuzz_jobs).
      {head + "vary:\n  surf.kd: {valeus: [0.7, 0.8]}\n",
       "jobs.yaml:4:12: the sweep over 'surf.kd' needs 'values: [...]'"},
      {head + "turntabel: 4\n",
       "jobs.yaml:3:1: unknown key 'turntabel' in the jobs file — did you mean 'turntable'?"},
      {head + "turntable: {views: 4, degree: 90}\n",
       "jobs.yaml:3:23: unknown key 'degree' in turntable — did you mean 'degrees'?"},
      {head + "turntable: {views: 0}\n", "jobs.yaml:3:20: turntable 'views' expects an integer"},
      {head + "size: 64by64\n", "jobs.yaml:3:7: 'size' expects WxH or [W, H]"},
      {head + "passes: 0\n",
       "jobs.yaml:3:9: 'passes' (progressive accumulation passes per item) expects"},
      {head + "seed: lucky\n",
       "jobs.yaml:3:7: 'seed' expects an integer 0..4294967295 or per-item"},
      {head + "vary:\n  kd: [1]\n", "jobs.yaml:4:3: cannot vary 'kd': write node.param"},
      {head + "vary:\n  size: [64x64, 0x3]\n", "jobs.yaml:4:17: 'size' expects WxH"},
      {head + "set: {surf.kd: 0.5}\nvary:\n  surf.kd: [1]\n",
       "jobs.yaml:5:3: 'surf.kd' is both set and varied: keep one"},
      {head + "set: {surf.kd: {a: 1}}\n", "jobs.yaml:3:16: 'surf.kd' takes a value"},
      {head + "set: {size: 64x64}\n",
       "jobs.yaml:3:7: 'size' is not node.param: 'size' is a top-level"},
      {head + "vary:\n  surf.kd: [0.5, 0.50]\n",
       "jobs.yaml:4:18: the sweep over 'surf.kd' has the value 0.5 twice"},
      {"strata-jobs: 1\ngraphs: []\n", "jobs.yaml:2:9: 'graphs' is empty"},
      {"strata-jobs: 1\nvary: {a.b: [1]}\n", "jobs.yaml:1:1: missing 'graphs'"},
      {"graphs: [a.yaml]\n",
       "jobs.yaml:1:1: missing format version: the file must start with "
       "'strata-jobs: 1'"},
      {"strata-jobs: 2\ngraphs: [a.yaml]\n",
       "jobs.yaml:1:14: jobs format version 2 is not supported"},
      {"strata: 1\nname: g\nnodes: {}\n", "jobs.yaml:1:1: this is a graph file, not a jobs file"},
      {head + "graphs: [b.yaml]\n", "jobs.yaml:3:1: key 'graphs' is given twice"},
      {head + "vary: {a.b: [1\n", "jobs.yaml:4:1: malformed YAML"},
      {"strata-jobs: 1\ngraphs: [{name: x}]\n",
       "jobs.yaml:2:10: a graph entry needs 'path: file.yaml'"},
      {"strata-jobs: 1\ngraphs: [a.yaml, {path: b/a.yaml}]\n",
       "items 0 and 1 are both named 'a': give one of the graph entries its own 'name:'"},
  };
  for (const auto& c : cases) {
    const std::string e = errors(c.text);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.text << "---\n" << e;
  }
}

TEST(BatchJobs, ExpandsTheProductWithTheLastKeyFastest) {
  const auto items = expandOk(kSweep);
  EXPECT_EQ(names(items),
            (std::vector<std::string>{"head_kd-0.7_gain-0", "head_kd-0.7_gain-0.5",
                                      "head_kd-0.7_gain-1", "head_kd-0.85_gain-0",
                                      "head_kd-0.85_gain-0.5", "head_kd-0.85_gain-1"}));
  ASSERT_EQ(items[4].sets.size(), 2u);
  EXPECT_EQ(items[4].sets[0].target, "surf.kd");
  EXPECT_EQ(items[4].sets[0].value.yaml, "0.85");
  EXPECT_EQ(items[4].sets[1].target, "comp.layers[beauty.specular].gain");
  EXPECT_EQ(items[4].sets[1].value.yaml, "0.5");
  EXPECT_EQ(items[4].suffix, "_kd-0.85_gain-0.5");
  for (size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i].index, i);
}

TEST(BatchJobs, InsertingASweepValueRenamesNothingElse) {
  const auto before = expandOk(kSweep);
  std::string text = kSweep;
  text.replace(text.find("[0, 0.5, 1]"), 11, "[0, 0.25, 0.5, 1]");
  const auto after = expandOk(text);
  EXPECT_EQ(after.size(), before.size() + 2);
  std::set<std::string> now;
  for (const auto& i : after) now.insert(i.name);
  for (const auto& i : before) EXPECT_TRUE(now.count(i.name)) << i.name;
  // Values name items the one way: 0.50 is 0.5, [64, 64] is 64x64.
  std::string spelled = kSweep;
  spelled.replace(spelled.find("[0, 0.5, 1]"), 11, "[0.0, 0.50, 1e0]");
  EXPECT_EQ(names(expandOk(spelled)), names(before));
  const auto sizes =
      expandOk("strata-jobs: 1\ngraphs: [h.yaml]\nvary: {size: [[64, 64], 32x16]}\n");
  EXPECT_EQ(names(sizes), (std::vector<std::string>{"h_size-64x64", "h_size-32x16"}));
  EXPECT_EQ(sizes[1].size, "32x16");
}

TEST(BatchJobs, SeedsComeFromValuesNeverFromPositions) {
  // Fixed by default (1, like strata render): a gain sweep keeps its noise and its passes.
  for (const auto& i : expandOk(kSweep)) EXPECT_EQ(i.seed, 1u);
  std::string perItem = std::string(kSweep) + "seed: per-item\n";
  const auto a = expandOk(perItem);
  std::set<uint32_t> distinct;
  for (const auto& i : a) distinct.insert(i.seed);
  EXPECT_EQ(distinct.size(), a.size());
  // Another value before them moves every item's position but no item's seed.
  perItem.replace(perItem.find("[0.7, 0.85]"), 11, "[0.5, 0.7, 0.85]");
  const auto b = expandOk(perItem);
  for (const auto& i : a) {
    const auto same =
        std::find_if(b.begin(), b.end(), [&](const Item& x) { return x.name == i.name; });
    ASSERT_NE(same, b.end());
    EXPECT_NE(same->index, i.index);
    EXPECT_EQ(same->seed, i.seed) << i.name;
  }
  const auto seeds =
      expandOk("strata-jobs: 1\ngraphs: [h.yaml]\nvary: {seed: [3, 9]}\npasses: 4\n");
  EXPECT_EQ(seeds[1].seed, 9u);
  EXPECT_EQ(seeds[1].passes, 4);
  EXPECT_EQ(seeds[1].name, "h_seed-9");
}

TEST(BatchJobs, TurntableViewsAreNumberedLikeFrames) {
  const auto items = expandOk(
      "strata-jobs: 1\ngraphs: [h.yaml]\npasses: 16\nvary: {surf.kd: [0.5]}\nturntable: 12\n");
  ASSERT_EQ(items.size(), 12u);
  EXPECT_EQ(items[0].name, "h_kd-0.5_0000");
  EXPECT_EQ(items[11].name, "h_kd-0.5_0011");
  EXPECT_EQ(items[11].view, 11);
  EXPECT_EQ(items[11].views, 12);
  EXPECT_EQ(items[11].passes, 16);  // accumulation passes per view, apart from the views
}

// A product that would not fit in memory is refused with its factors before anything is made
// (a plan allocates every item): 1 graph x 1000 x 1000 (a.b) x 1000 views = 10^9.
TEST(BatchJobs, AProductBeyondTheItemLimitIsRefusedWithItsFactors) {
  std::string values = "[";
  for (int i = 0; i < 1000; ++i) values += (i ? ", " : "") + std::to_string(i);
  values += "]";
  const std::string text = "strata-jobs: 1\ngraphs: [h.yaml]\nvary:\n  surf.kd: " + values +
                           "\n  a.b: " + values + "\nturntable: 1000\n";
  const std::string e = errors(text);
  EXPECT_NE(e.find("jobs.yaml:1:1"), std::string::npos) << e;
  EXPECT_NE(e.find("1 graph(s) x 1000 (surf.kd) x 1000 (a.b) x 1000 views = 1000000000 items"),
            std::string::npos)
      << e;
  // Exactly at the limit it expands: 1000 x 1000.
  const std::string atLimit =
      "strata-jobs: 1\ngraphs: [h.yaml]\nvary:\n  surf.kd: " + values + "\nturntable: 1000\n";
  Diagnostics d;
  const auto items = expandJobs(parseOk(atLimit), d);
  EXPECT_TRUE(d.ok()) << d.str();
  EXPECT_EQ(items.size(), kMaxItems);
}

TEST(BatchJobs, ShardsCoverEveryItemOnceInRuns) {
  for (size_t items : {0u, 1u, 5u, 6u, 7u, 100u})
    for (int n : {1, 2, 3, 7, 150}) {
      std::vector<int> owner(items, -1);
      size_t smallest = items, largest = 0;
      for (int k = 0; k < n; ++k) {
        const Range r = shardRange(items, {k, n});
        smallest = std::min(smallest, r.last - r.first);
        largest = std::max(largest, r.last - r.first);
        for (size_t i = r.first; i < r.last; ++i) {
          EXPECT_EQ(owner[i], -1) << i;
          owner[i] = k;
          EXPECT_EQ(shardOf(i, items, n), k);
        }
      }
      EXPECT_TRUE(std::none_of(owner.begin(), owner.end(), [](int o) { return o < 0; }));
      if (items > 0) {
        EXPECT_LE(largest - smallest, 1u) << items << " over " << n;
      }
    }
  Shard s;
  EXPECT_EQ(parseShard("2/3", s), "");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_NE(parseShard("3/2", s).find("K must be from 0 to 1"), std::string::npos);
  EXPECT_NE(parseShard("0/0", s).find("N must be at least 1"), std::string::npos);
  EXPECT_NE(parseShard("-1/2", s).find("K must be"), std::string::npos);
  for (const char* bad : {"1", "a/b", "1/", "/2", "1/2/3", "1 /2"})
    EXPECT_NE(parseShard(bad, s).find("--shard expects K/N"), std::string::npos) << bad;
}

namespace {

// `out` is the Output's path; `tail` more of the file (an animation).
Graph headGraph(const std::string& out = "exr/head.exr", const std::string& tail = "") {
  Diagnostics d;
  Graph g = parseGraph(
      "strata: 1\nname: head\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere}\n"
      "  cam: {type: Camera, azimuth: 35}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  surf: {type: Surfaces, iso: [0.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse, beauty.specular]}\n"
      "  out: {type: Output, image: comp, path: " +
          out + ", png: head.png}\n" + tail,
      "g/head.yaml", builtinRegistry(), d);
  EXPECT_TRUE(d.ok()) << d.str();
  return g;
}

double number(const Graph& g, const std::string& node, const std::string& param) {
  const NodeSpec* n = g.find(node);
  return ParamView(builtinRegistry().find(n->type)->params, n->params).number(param);
}

}  // namespace

TEST(BatchJobs, AnItemAppliesThroughTheGraphEditor) {
  const auto items = expandOk(std::string(kSweep) + "size: 48x24\nturntable: {views: 8}\n");
  const Item& it = items[8 * 4 + 3];  // kd 0.85, gain 0.5, view 3
  ASSERT_EQ(it.name, "head_kd-0.85_gain-0.5_0003");
  Diagnostics d;
  std::vector<std::string> applied;
  const Graph g = applyItem(headGraph(), it, builtinRegistry(), d, &applied);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_EQ(number(g, "surf", "kd"), 0.85);
  EXPECT_EQ(std::get<double>(g.find("comp")->input("layers")->links[1].attrs[0].value), 0.5);
  EXPECT_EQ(number(g, "cam", "width"), 48);
  EXPECT_EQ(number(g, "cam", "height"), 24);
  EXPECT_DOUBLE_EQ(number(g, "cam", "azimuth"), 35 + 3 * 360.0 / 8);  // from the graph's own view
  EXPECT_EQ(std::get<std::string>(g.find("out")->param("path")->value),
            "exr/head_kd-0.85_gain-0.5_0003.exr");
  EXPECT_EQ(std::get<std::string>(g.find("out")->param("png")->value),
            "head_kd-0.85_gain-0.5_0003.png");
  EXPECT_EQ(applied,
            (std::vector<std::string>{"surf.kd=0.85", "comp.layers[beauty.specular].gain=0.5",
                                      "size=48x24", "cam.azimuth=170"}));
}

TEST(BatchJobs, ANamedGraphEntryWritesIntoItsOwnFolder) {
  // One graph twice, with other settings: the named entry's files go to a folder of its name.
  const auto items = expandOk(
      "strata-jobs: 1\ngraphs: [g/head.yaml, {path: g/head.yaml, name: hq, set: {surf.kd: 1}}]\n");
  ASSERT_EQ(names(items), (std::vector<std::string>{"head", "hq"}));
  Diagnostics d;
  const Graph plain = applyItem(headGraph(), items[0], builtinRegistry(), d);
  const Graph hq = applyItem(headGraph(), items[1], builtinRegistry(), d);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_EQ(std::get<std::string>(plain.find("out")->param("path")->value), "exr/head.exr");
  EXPECT_EQ(std::get<std::string>(hq.find("out")->param("path")->value), "hq/exr/head.exr");
  EXPECT_EQ(std::get<std::string>(hq.find("out")->param("png")->value), "hq/head.png");
  EXPECT_EQ(number(hq, "surf", "kd"), 1);
}

TEST(BatchJobs, ASweepOverWhatTheGraphLacksIsAnErrorAtTheSweep) {
  const std::string text =
      "strata-jobs: 1\ngraphs: [g/head.yaml]\nvary:\n"
      "  surf.kdd: [0.5]\n"
      "  comp.layers[ao].gain: [1]\n"
      "  comp.layers.1.gain: [-1]\n"
      "turntable: {views: 2, camera: sky}\n";
  const auto items = expandOk(text);
  Diagnostics d;
  applyItem(headGraph(), items[0], builtinRegistry(), d);
  const std::string e = d.str();
  EXPECT_NE(e.find("jobs.yaml:4:3: 'surf.kdd' in head.yaml: Surfaces has no parameter 'kdd' — did "
                   "you mean 'kd'?"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("jobs.yaml:5:3: 'comp.layers[ao].gain' in head.yaml: no link of comp.layers "
                   "comes from 'ao'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("jobs.yaml:6:3: 'comp.layers.1.gain' in head.yaml: parameter 'gain' = -1 is out "
                   "of range"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("jobs.yaml:7:12: turntable in head.yaml: 'sky' is not a Camera"),
            std::string::npos)
      << e;
}

TEST(BatchJobs, TwoItemsWritingOneFileIsAnError) {
  const auto items = expandOk("strata-jobs: 1\ngraphs: [a.yaml, {path: a.yaml, name: a2}]\n");
  Diagnostics d;
  checkCollisions(items, {{"/o/a.exr", "/o/a.png"}, {"/o/b.exr", "/o/a.png"}}, "jobs.yaml", d);
  EXPECT_NE(d.str().find("items 'a' and 'a2' both write /o/a.png"), std::string::npos) << d.str();
  Diagnostics twice;
  checkCollisions(items, {{"/o/a.exr", "/o/a.exr"}, {}}, "jobs.yaml", twice);
  EXPECT_NE(twice.str().find("item 'a' writes /o/a.exr twice"), std::string::npos) << twice.str();
  Diagnostics fine;
  checkCollisions(items, {{"/o/a.exr"}, {"/o/a2.exr"}}, "jobs.yaml", fine);
  EXPECT_TRUE(fine.ok());
}

TEST(BatchJobs, AShotIsOneItemPerFrameFramesFastestAndNamedByNumber) {
  const JobsFile j = parseOk(std::string(kSweep) + "shot: {range: 3-6, step: 2}\n");
  EXPECT_TRUE(j.shot.on);
  EXPECT_EQ(j.shot.range, "3-6");
  EXPECT_EQ(j.shot.step, 2);
  EXPECT_TRUE(parseOk(std::string(kSweep) + "shot: true\n").shot.on);
  EXPECT_FALSE(parseOk(std::string(kSweep) + "shot: false\n").shot.on);
  EXPECT_EQ(parseOk(std::string(kSweep) + "shot: 12-24\n").shot.range, "12-24");
  // Frames 3 and 5 of the graph, after the 6 sweep points: 12 items, a sweep point's frames
  // side by side, so a shard's run is a contiguous run of frames.
  Diagnostics d;
  const auto items = expandJobs(j, d, {{3, 5}});
  ASSERT_TRUE(d.ok()) << d.str();
  ASSERT_EQ(items.size(), 12u);
  EXPECT_EQ(items[0].name, "head_kd-0.7_gain-0.0003");
  EXPECT_EQ(items[1].name, "head_kd-0.7_gain-0.0005");
  EXPECT_EQ(items[11].name, "head_kd-0.85_gain-1.0005");
  EXPECT_TRUE(items[1].shot);
  EXPECT_EQ(items[1].frame, 5);
  // Two shards of 12: frames 3, 5 of each of the first three sweep points, then the rest.
  EXPECT_EQ(shardRange(items.size(), {0, 2}).last, 6u);
  // Bad forms, and a shot beside a turntable.
  EXPECT_NE(errors(std::string(kSweep) + "shot: {step: 0}\n").find("shot 'step'"),
            std::string::npos);
  EXPECT_NE(errors(std::string(kSweep) + "shot: {rnage: 1-4}\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(errors(std::string(kSweep) + "shot: [1, 4]\n").find("'shot' is true"),
            std::string::npos);
  EXPECT_NE(errors(std::string(kSweep) + "shot: true\nturntable: 4\n").find("not both"),
            std::string::npos);
}

TEST(BatchJobs, AShotsFrameAppliesItsTracksAndNumbersItsFilesAfterTheSuffix) {
  // The graph with a shot: the camera turns 0 -> 80 over frames 1-9, linearly.
  const Graph g = headGraph(
      "exr/head.####.exr",
      "animation:\n  frames: [1, 9]\n  tracks:\n    cam.azimuth: [[1, 0, linear], [9, 80]]\n");
  Diagnostics d;
  const JobsFile j =
      parseOk("strata-jobs: 1\ngraphs: [g/head.yaml]\nvary: {surf.kd: [0.7]}\nshot: true\n");
  const auto items = expandJobs(j, d, {{1, 2, 3}});
  ASSERT_EQ(items.size(), 3u);
  std::vector<std::string> applied;
  const Graph f3 = applyItem(g, items[2], builtinRegistry(), d, &applied);
  ASSERT_TRUE(d.ok()) << d.str();
  EXPECT_DOUBLE_EQ(number(f3, "cam", "azimuth"), 20);  // 80 · (3 − 1) / 8
  EXPECT_EQ(number(f3, "surf", "kd"), 0.7);
  EXPECT_EQ(std::get<std::string>(f3.find("out")->param("path")->value),
            "exr/head_kd-0.7.0003.exr");
  EXPECT_EQ(std::get<std::string>(f3.find("out")->param("png")->value), "head_kd-0.7.0003.png");
  EXPECT_EQ(applied, (std::vector<std::string>{"surf.kd=0.7", "frame=3", "cam.azimuth=20"}));
}
