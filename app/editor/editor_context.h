#pragma once
// What the editor's panels share: the graph behind its command layer, the live renderer, the
// log and the selection. Panels read the graph and change it only through `edit`.
#include <set>
#include <string>

#include "editor/live_render.h"
#include "editor/log_panel.h"
#include "graph/graph_editor.h"
#include "graph/registry.h"

namespace strata::editor {

struct EditorContext {
  GraphEditor& edit;
  const Registry& reg;
  LiveRender& live;
  Log& log;
  std::set<std::string> selection;
  std::string focus;     // the node the inspector shows: the last one clicked
  std::string viewNode;  // what the viewport shows, and its port ("" = first output)
  std::string viewPort;
  // The shot's current frame (the timeline's) and the graph as that frame sets it: what the
  // viewport renders and what the inspector shows of keyed values. Null without a shot.
  int64_t frame = 1;
  const Graph* shown = nullptr;

  // Applies a command's result: true when it worked, else the reason goes to the log.
  bool ok(const std::string& commandResult) {
    if (commandResult.empty()) return true;
    log.error(commandResult);
    return false;
  }
  void select(const std::string& id) {
    selection = {id};
    focus = id;
    if (viewNode != id) {
      viewNode = id;
      viewPort.clear();
    }
  }
};

}  // namespace strata::editor
