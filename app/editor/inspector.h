#pragma once
// The focused node's parameters, one widget each from its declaration, and its inputs: a
// source picker for single inputs, and for lists (the Composite's layer stack) a row per link
// with its attributes (gain, blend mode, on/off), reorder and remove, and an "add" picker.
#include <string>

#include "editor/editor_context.h"
#include "editor/file_browser.h"

namespace strata::editor {

class Inspector {
 public:
  void draw(EditorContext& ctx);

 private:
  void params(EditorContext& ctx, const NodeSpec& n, const NodeDecl& d);
  void inputs(EditorContext& ctx, const NodeSpec& n, const NodeDecl& d);
  void layerStack(EditorContext& ctx, const NodeSpec& n, const InputDecl& in);
  // Every "node.port" that could feed node.input now.
  std::vector<std::string> candidates(EditorContext& ctx, const std::string& node,
                                      const std::string& input) const;

  FileBrowser browser_;
  std::string browseNode_, browseParam_;
  std::string renameBuffer_, renameFor_;
};

}  // namespace strata::editor
