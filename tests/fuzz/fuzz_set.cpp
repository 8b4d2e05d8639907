// The `--set node.param=value` parser (applyOverride), one assignment per input line, against
// a graph that has every kind of parameter. Each either applies or returns its error; the graph
// then still compiles or says why.
#include <cstdint>
#include <sstream>
#include <string>

#include "graph/compiler.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

using namespace strata;

namespace {

const char* kGraph =
    "strata: 1\nname: f\nnodes:\n"
    "  vol: {type: Volume, procedural: sphere, dims: [8, 8, 8]}\n"
    "  tf: {type: TransferFunction, opacity: [[0, 0], [1, 0.5]]}\n"
    "  sky: {type: Environment, kind: gradient}\n"
    "  cam: {type: Camera, width: 16, height: 16}\n"
    "  surf: {type: Surfaces, iso: [0.3, 0.6], kd: [0.8, 0.7]}\n"
    "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
    "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
    "  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf}\n"
    "  comp: {type: Composite, layers: [beauty.diffuse, {input: sss, gain: 0.5}]}\n"
    "  out: {type: Output, image: comp, path: o.exr}\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Graph base = [] {
    Diagnostics d;
    return parseGraph(kGraph, "f.yaml", builtinRegistry(), d);
  }();
  const Registry& reg = builtinRegistry();
  Graph g = base;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  while (std::getline(in, line)) (void)applyOverride(g, reg, line);
  Diagnostics d;
  (void)compileGraph(g, reg, d);
  (void)saveGraph(g, reg);
  return 0;
}
