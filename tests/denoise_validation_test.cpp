// Denoise's validation without GL: its layer must descend from the FirstHit that made its hit
// bundle; another FirstHit, or one of another size, is a clear error at the link, naming what
// would be valid.
#include <gtest/gtest.h>

#include "graph/compiler.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

namespace {

std::string errors(const std::string& denoise, const std::string& cam2 = "width: 64, height: 64") {
  Diagnostics d;
  const Graph g = parseGraph(
      "strata: 1\nname: t\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  cam: {type: Camera, width: 64, height: 64}\n"
      "  cam2: {type: Camera, " +
          cam2 +
          "}\n"
          "  surf: {type: Surfaces, iso: [0.5]}\n"
          "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
          "  hit2: {type: FirstHit, volume: vol, camera: cam2, surfaces: surf}\n"
          "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
          "  dn: {type: Denoise, " +
          denoise +
          "}\n"
          "  comp: {type: Composite, layers: [dn]}\n"
          "  out: {type: Output, image: comp, path: o.exr}\n",
      "g.yaml", builtinRegistry(), d);
  if (d.ok()) compileGraph(g, builtinRegistry(), d);
  return d.str();
}

}  // namespace

TEST(DenoiseValidation, TheLayerAndTheHitBundleComeFromOneFirstHit) {
  EXPECT_EQ(errors("layer: beauty.diffuse, hit: hit"), "");
  EXPECT_EQ(errors("layer: beauty.specular, hit: hit, albedo: hit.albedo"), "");
  EXPECT_EQ(errors("layer: hit.mask, hit: hit"), "");  // FirstHit's own layer
}

TEST(DenoiseValidation, AnotherFirstHitIsAnErrorAtTheLink) {
  // Same size, another FirstHit: the message names both and the bundle that would do.
  EXPECT_EQ(errors("layer: beauty.diffuse, hit: hit2"),
            "g.yaml:12:51: node 'dn': the layer 'beauty.diffuse' does not descend from 'hit2', "
            "the FirstHit of input 'hit': the filter must be guided by the G-buffer the layer "
            "was rendered with; link 'hit' to hit.hit\n");
}

TEST(DenoiseValidation, AHitBundleOfAnotherSizeSaysSo) {
  EXPECT_EQ(errors("layer: beauty.diffuse, hit: hit2", "width: 128, height: 96"),
            "g.yaml:12:51: node 'dn': the layer 'beauty.diffuse' does not descend from 'hit2', "
            "the FirstHit of input 'hit': the filter must be guided by the G-buffer the layer "
            "was rendered with (the hit bundle is 128x96, the layer 64x64); link 'hit' to "
            "hit.hit\n");
}
