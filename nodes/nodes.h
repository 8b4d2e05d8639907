#pragma once
// Every built-in node type. The registry is static: adding a node type adds its file here and
// one line in builtin.cpp, nothing in the executor or the editor.
#include <string>
#include <vector>

#include "graph/graph.h"
#include "graph/node_decl.h"
#include "graph/registry.h"

namespace strata::nodes {

NodeDecl volumeDecl();
NodeDecl transferFunctionDecl();
NodeDecl environmentDecl();
NodeDecl cameraDecl();
NodeDecl surfacesDecl();
NodeDecl cutPlaneDecl();
NodeDecl cutSphereDecl();
NodeDecl cutBoxDecl();
NodeDecl cutawayDecl();
NodeDecl firstHitDecl();
NodeDecl isoBeautyDecl();
NodeDecl shadeDecl();
NodeDecl ambientOcclusionDecl();
NodeDecl scatterDecl();
NodeDecl fastScatterDecl();
NodeDecl transmissionDecl();
NodeDecl lightCacheDecl();
NodeDecl denoiseDecl();
NodeDecl compositeDecl();
NodeDecl outputDecl();

// What an Output node's layers are called, and the files it writes as its parameters name them
// (relative ones resolve against the run's output folder): the EXR, the PNG and, with
// png_layers, a PNG per layer. GL-free, so a batch can check every item's files before rendering.
struct LayerSource {
  std::string name;  // the link's `name`, or ""
  PortType type;
  std::string node, port;  // the source and its port's real name
};
std::vector<std::string> layerNames(const std::vector<LayerSource>& links);
std::vector<std::string> outputFiles(const NodeSpec& out, const Graph& g, const Registry& reg);

}  // namespace strata::nodes

namespace strata {
void registerBuiltinNodes(Registry& reg);
const Registry& builtinRegistry();  // built once, read-only
}  // namespace strata
