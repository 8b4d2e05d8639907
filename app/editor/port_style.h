#pragma once
// One colour per port type, so a user sees at a glance which pins can be linked.
#include <imgui.h>

#include "graph/node_decl.h"

namespace strata::editor {

ImU32 portColor(PortType t);
ImU32 categoryColor(NodeCategory c);  // node title bars

}  // namespace strata::editor
