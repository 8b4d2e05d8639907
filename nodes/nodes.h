#pragma once
// Every built-in node type. The registry is static: adding a node type adds its file here and
// one line in builtin.cpp, nothing in the executor or the editor.
#include "graph/node_decl.h"
#include "graph/registry.h"

namespace strata::nodes {

NodeDecl volumeDecl();
NodeDecl transferFunctionDecl();
NodeDecl environmentDecl();
NodeDecl cameraDecl();
NodeDecl surfacesDecl();
NodeDecl firstHitDecl();
NodeDecl isoBeautyDecl();
NodeDecl shadeDecl();
NodeDecl ambientOcclusionDecl();
NodeDecl scatterDecl();
NodeDecl fastScatterDecl();
NodeDecl transmissionDecl();
NodeDecl denoiseDecl();
NodeDecl compositeDecl();
NodeDecl outputDecl();

}  // namespace strata::nodes

namespace strata {
void registerBuiltinNodes(Registry& reg);
const Registry& builtinRegistry();  // built once, read-only
}  // namespace strata
