#include "editor/port_style.h"

namespace strata::editor {

ImU32 portColor(PortType t) {
  switch (t) {
    case PortType::Volume:
      return IM_COL32(230, 120, 60, 255);
    case PortType::Transfer:
      return IM_COL32(220, 190, 70, 255);
    case PortType::Environment:
      return IM_COL32(90, 190, 230, 255);
    case PortType::Camera:
      return IM_COL32(170, 130, 230, 255);
    case PortType::Surfaces:
      return IM_COL32(140, 200, 90, 255);
    case PortType::Hit:
      return IM_COL32(230, 90, 150, 255);
    case PortType::Color:
      return IM_COL32(245, 245, 245, 255);
    case PortType::Scalar:
      return IM_COL32(150, 150, 150, 255);
    case PortType::Depth:
      return IM_COL32(80, 120, 200, 255);
    case PortType::Normal:
      return IM_COL32(120, 200, 200, 255);
    case PortType::Position:
      return IM_COL32(200, 160, 120, 255);
    case PortType::LightCache:
      return IM_COL32(240, 210, 120, 255);
    case PortType::Cut:
      return IM_COL32(235, 70, 70, 255);
  }
  return IM_COL32(255, 255, 255, 255);
}

ImU32 categoryColor(NodeCategory c) {
  switch (c) {
    case NodeCategory::Resource:
      return IM_COL32(52, 84, 120, 255);
    case NodeCategory::Pass:
      return IM_COL32(110, 68, 40, 255);
    case NodeCategory::Output:
      return IM_COL32(48, 100, 60, 255);
  }
  return IM_COL32(80, 80, 80, 255);
}

}  // namespace strata::editor
