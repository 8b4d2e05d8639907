#pragma once
// Named screen rectangles of the last drawn frame: pins, nodes, inspector widgets. Scripts aim
// their mouse at these names, so a test says "drag out:hit.hit to in:ao.hit" instead of pixel
// coordinates that break when the layout changes.
#include <imgui.h>

#include <map>
#include <string>
#include <vector>

namespace strata::editor {

struct MarkedRect {
  ImVec2 min, max;
  // What of the window it was drawn in shows (its clip rectangle): a widget scrolled out of
  // view, or a node panned off the canvas, is laid out but not visible.
  ImVec2 clipMin{-1e30f, -1e30f}, clipMax{1e30f, 1e30f};
  ImVec2 centre() const { return {(min.x + max.x) * 0.5f, (min.y + max.y) * 0.5f}; }
  bool shows(ImVec2 p) const {
    return p.x >= clipMin.x && p.x < clipMax.x && p.y >= clipMin.y && p.y < clipMax.y;
  }
  bool visible() const {  // any of it
    return min.x < clipMax.x && max.x > clipMin.x && min.y < clipMax.y && max.y > clipMin.y;
  }
};

class UiMarks {
 public:
  void beginFrame();  // the marks of the frame before stay readable until endFrame
  void endFrame();
  // Records the current window's clip rectangle with it.
  void mark(const std::string& name, ImVec2 min, ImVec2 max);
  void markLastItem(const std::string& name);             // ImGui's last item
  const MarkedRect* find(const std::string& name) const;  // in the last complete frame
  std::vector<std::string> names() const;

 private:
  std::map<std::string, MarkedRect> current_, previous_;
};

UiMarks& marks();  // the editor's one set

}  // namespace strata::editor
