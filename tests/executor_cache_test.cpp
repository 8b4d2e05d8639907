// The executor's cache: what re-runs after an edit, and what a pruned node costs (nothing).
#include <gtest/gtest.h>

#include "exec/executor.h"
#include "nodes.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

struct Fixture {
  test::TempDir dir;
  Executor exec{test::gpu(), builtinRegistry()};
  RunSettings rs;
  Graph g;
  Fixture(const std::string& yaml) {
    g = test::graphFromText(yaml, dir.path().string());
    rs.graphDir = dir.path().string();
    rs.outputDir = dir.path().string();
    exec.setGraph(g);
  }
  std::vector<std::string> executed(const RunReport& r) {
    std::vector<std::string> ids;
    for (const auto& n : r.nodes)
      if (n.executed) ids.push_back(n.id);
    return ids;
  }
};

std::string scene() {
  return test::sphereScene("iso: [0.5]", "kind: uniform", 32, test::kTwoLayerComposite,
                           "hit.depth");
}

}  // namespace

TEST(ExecutorCache, SecondRunWithNothingChangedDoesNoWork) {
  Fixture f(scene());
  const RunReport first = f.exec.run(f.rs);
  EXPECT_EQ(first.executed, 8);
  const auto dispatches = test::gpu().counters().dispatches;
  const auto textures = test::gpu().counters().textures;
  const RunReport second = f.exec.run(f.rs);
  EXPECT_EQ(second.executed, 0);
  EXPECT_EQ(test::gpu().counters().dispatches, dispatches);
  EXPECT_EQ(test::gpu().counters().textures, textures);
}

TEST(ExecutorCache, GainChangeReRunsCompositeAndOutputOnly) {
  Fixture f(scene());
  f.exec.run(f.rs);
  f.g.find("comp")->inputRef("layers").links[1].attrs[0].value = 0.9;
  f.exec.setGraph(f.g);
  const RunReport r = f.exec.run(f.rs);
  EXPECT_EQ(f.executed(r), (std::vector<std::string>{"comp", "out"}));
  EXPECT_EQ(f.exec.executions("hit"), 1);
  EXPECT_EQ(f.exec.executions("beauty"), 1);
  EXPECT_EQ(f.exec.executions("comp"), 2);
}

TEST(ExecutorCache, ParameterChangeReRunsTheNodeAndWhatDependsOnIt) {
  Fixture f(scene());
  f.exec.run(f.rs);
  f.g.find("hit")->setParam("step", 0.25);
  f.exec.setGraph(f.g);
  EXPECT_EQ(f.executed(f.exec.run(f.rs)),
            (std::vector<std::string>{"hit", "beauty", "comp", "out"}));
  // The seed reaches only stochastic passes and what reads them.
  f.rs.seed = 99;
  EXPECT_EQ(f.executed(f.exec.run(f.rs)), (std::vector<std::string>{"beauty", "comp", "out"}));
}

TEST(ExecutorCache, RewiringKeepsCleanUpstreamResults) {
  Fixture f(scene());
  f.exec.run(f.rs);
  auto& layers = f.g.find("comp")->inputRef("layers").links;
  layers.pop_back();  // remove the specular layer
  f.exec.setGraph(f.g);
  EXPECT_EQ(f.executed(f.exec.run(f.rs)), (std::vector<std::string>{"comp", "out"}));
}

TEST(ExecutorCache, PrunedNodeCostsNothing) {
  // Same graph with and without an unreachable IsoBeauty that would need its own shader
  // variant (gradient sky): identical dispatches, textures and shader compiles.
  const std::string extra =
      "  grad: {type: Environment, kind: gradient}\n"
      "  unused: {type: IsoBeauty, hit: hit, environment: grad, diffuse_samples: 3}\n";
  auto cost = [](const std::string& yaml) {
    GpuServices fresh(STRATA_SHADER_DIR, test::gpu().info());
    test::TempDir dir;
    Executor exec(fresh, builtinRegistry());
    exec.setGraph(test::graphFromText(yaml, dir.path().string()));
    RunSettings rs;
    rs.outputDir = dir.path().string();
    const RunReport r = exec.run(rs);
    for (const auto& n : r.nodes) EXPECT_NE(n.id, "unused");
    EXPECT_EQ(exec.executions("unused"), 0);
    return std::tuple{fresh.counters().dispatches, fresh.counters().textures,
                      fresh.shaders().compileCount(), exec.compiled().pruned};
  };
  const auto with = cost(
      test::sphereScene("iso: [0.5]", "kind: uniform", 16, test::kTwoLayerComposite + extra, ""));
  const auto without =
      cost(test::sphereScene("iso: [0.5]", "kind: uniform", 16, test::kTwoLayerComposite, ""));
  EXPECT_EQ(std::get<0>(with), std::get<0>(without));
  EXPECT_EQ(std::get<1>(with), std::get<1>(without));
  EXPECT_EQ(std::get<2>(with), std::get<2>(without));
  EXPECT_EQ(std::get<3>(with), (std::vector<std::string>{"grad", "unused"}));
}

TEST(ExecutorCache, GpuTimesAreMeasured) {
  Fixture f(scene());
  const RunReport r = f.exec.run(f.rs);
  double total = 0;
  for (const auto& n : r.nodes) {
    EXPECT_GE(n.gpuMs, 0.0);
    total += n.gpuMs;
  }
  EXPECT_GT(total, 0.0);
}

TEST(ExecutorCache, ShadersAreSpecializedToTheGraph) {
  // Refraction code is compiled only where a surface refracts; the surface count and the
  // environment kind are compiled in.
  auto keys = [](const std::string& ior) {
    GpuServices fresh(STRATA_SHADER_DIR, test::gpu().info());
    test::TempDir dir;
    Executor exec(fresh, builtinRegistry());
    exec.setGraph(test::graphFromText(
        test::sphereScene("iso: [0.3, 0.6], ior: " + ior, "kind: gradient", 8,
                          "  tf: {type: TransferFunction}\n"
                          "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf}\n"
                          "  comp: {type: Composite, layers: [sc]}\n",
                          ""),
        dir.path().string()));
    RunSettings rs;
    rs.outputDir = dir.path().string();
    exec.run(rs);
    std::string all;
    for (const auto& k : fresh.shaders().compiledKeys()) all += k + "\n";
    return all;
  };
  const std::string straight = keys("1"), refracting = keys("1.4");
  EXPECT_NE(straight.find("scatter.comp|NUM_SURFACES=2|MODE=0|REFRACTION=0|ENV_KIND=1"),
            std::string::npos)
      << straight;
  EXPECT_EQ(straight.find("REFRACTION=1"), std::string::npos) << straight;
  EXPECT_NE(refracting.find("REFRACTION=1"), std::string::npos) << refracting;
  EXPECT_EQ(straight.find("iso_beauty.comp"), std::string::npos)
      << "IsoBeauty is pruned: no shader";
}

TEST(ExecutorCache, ReRunningANodeReusesItsTextures) {
  // A gain change re-runs the composite; it writes into the texture it had, not a new one.
  Fixture f(scene());
  f.exec.run(f.rs);
  const auto textures = test::gpu().counters().textures;
  f.g.find("comp")->inputRef("layers").links[1].attrs[0].value = 0.25;
  f.exec.setGraph(f.g);
  f.exec.run(f.rs);
  EXPECT_EQ(test::gpu().counters().textures, textures);
}

namespace {

// Runs `frames` ticks towards a frame target, as a batch renders one item; returns beauty's
// diffuse layer at the end.
test::Pixels renderItem(Fixture& f, int frames, int& tick) {
  f.rs.frameTarget = frames;
  for (int i = 0; i < frames; ++i) {
    f.rs.frame = tick++;
    f.rs.writeOutputs = i + 1 == frames;
    f.exec.run(f.rs);
  }
  return test::readBack(*f.exec.output("beauty", "diffuse"));
}

}  // namespace

TEST(ExecutorCache, FrameTargetKeepsAnEstimateOfExactlyThatManyFrames) {
  Fixture f(scene());
  int tick = 0;
  renderItem(f, 4, tick);
  EXPECT_EQ(f.exec.frames("beauty"), 4);
  EXPECT_EQ(f.exec.executions("beauty"), 4);
  // The next item of a gain sweep: the passes keep their 4 frames, the composite re-runs once.
  f.g.find("comp")->inputRef("layers").links[1].attrs[0].value = 0.9;
  f.exec.setGraph(f.g);
  const int compBefore = f.exec.executions("comp");
  renderItem(f, 4, tick);
  EXPECT_EQ(f.exec.executions("beauty"), 4);
  EXPECT_EQ(f.exec.frames("beauty"), 4);
  EXPECT_EQ(f.exec.executions("comp"), compBefore + 1);
  // More frames continue the estimate, fewer start it over; either way the result is what a
  // fresh render of that many frames gives, bit for bit (an estimate depends on seed and count).
  const test::Pixels six = renderItem(f, 6, tick);
  EXPECT_EQ(f.exec.frames("beauty"), 6);
  EXPECT_EQ(f.exec.executions("beauty"), 6);
  const test::Pixels two = renderItem(f, 2, tick);
  EXPECT_EQ(f.exec.frames("beauty"), 2);
  for (int frames : {6, 2}) {
    Fixture fresh(scene());
    fresh.g.find("comp")->inputRef("layers").links[1].attrs[0].value = 0.9;
    fresh.exec.setGraph(fresh.g);
    int t = 0;
    const test::Pixels want = renderItem(fresh, frames, t);
    EXPECT_EQ((frames == 6 ? six : two).rgba, want.rgba) << frames << " frames";
  }
}
