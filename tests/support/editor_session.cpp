#include "support/editor_session.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "graph/graph_yaml.h"
#include "nodes.h"

namespace strata::test {

const char* const kSphereGraph =
    "strata: 1\n"
    "name: ed\n"
    "nodes:\n"
    "  ball: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
    "  sky: {type: Environment, kind: gradient}\n"
    "  cam: {type: Camera, width: 96, height: 96, azimuth: 30, elevation: 20, distance: 1.6}\n"
    "  surf: {type: Surfaces, iso: [0.5], kd: 0.8, ks: 0.4, shininess: 60, color: [[0.9, 0.5, "
    "0.3]]}\n"
    "  hit: {type: FirstHit, volume: ball, camera: cam, surfaces: surf}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
    "specular_samples: 4}\n"
    "  comp:\n"
    "    type: Composite\n"
    "    background: environment\n"
    "    environment: sky\n"
    "    camera: cam\n"
    "    layers:\n"
    "      - {input: beauty.diffuse, gain: 0.5}\n"
    "      - beauty.specular\n"
    "  out: {type: Output, image: comp, path: ed.exr}\n";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Graph loadSavedGraph(const std::string& path) {
  Diagnostics d;
  Graph g = loadGraphFile(path, builtinRegistry(), d);
  EXPECT_TRUE(d.ok()) << d.str() << "\n" << readFile(path);
  return g;
}

EditorSession::EditorSession(const std::string& text) : graph(dir.file("ed.yaml")) {
  writeText(graph, text);
}

int EditorSession::edit(const std::string& script, std::string* log, const std::string& extra,
                        const std::string& env) {
  EXPECT_NE(std::getenv("DISPLAY"), nullptr)
      << "the editor tests need an X display: ctest runs them under xvfb-run";
  const std::string s = dir.file("script.txt");
  writeText(s, script);
  std::string out;
  const int status = runStrataWith(
      env, "edit " + graph + " --script " + s + " --window 1600x1000 --preview-divisor 1 " + extra,
      &out);
  if (log) *log = out;
  return status;
}

}  // namespace strata::test
