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
  ImVec2 centre() const { return {(min.x + max.x) * 0.5f, (min.y + max.y) * 0.5f}; }
};

class UiMarks {
 public:
  void beginFrame();  // the marks of the frame before stay readable until endFrame
  void endFrame();
  void mark(const std::string& name, ImVec2 min, ImVec2 max);
  void markLastItem(const std::string& name);             // ImGui's last item
  const MarkedRect* find(const std::string& name) const;  // in the last complete frame
  std::vector<std::string> names() const;

 private:
  std::map<std::string, MarkedRect> current_, previous_;
};

UiMarks& marks();  // the editor's one set

}  // namespace strata::editor
