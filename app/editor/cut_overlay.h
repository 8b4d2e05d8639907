#pragma once
// The cuts in the viewport: each Cutaway's shapes drawn as outlines over the image (where the
// volume's box meets them), with a handle per movable value (a plane's offset, a box's faces, a
// sphere's radius). A drag that starts on a handle moves that value, as one undo step; a drag
// anywhere else still orbits. The geometry is core/cut/cut_view's.
#include <imgui.h>

#include <string>

#include "editor/editor_context.h"

namespace strata::editor {

class CutOverlay {
 public:
  // Call before the viewport's orbit button, so a press on a handle is the handle's. `image`
  // is the image's rectangle on screen; `camera` the Camera node that renders it.
  void draw(EditorContext& ctx, const std::string& camera, ImVec2 imageMin, ImVec2 imageSize);
  bool dragging() const { return !dragging_.empty(); }

 private:
  std::string dragging_;  // the handle's mark while a drag holds it
};

}  // namespace strata::editor
