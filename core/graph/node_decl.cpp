#include "graph/node_decl.h"

#include <algorithm>

namespace strata {

const char* toString(PortType t) {
  switch (t) {
    case PortType::Volume:
      return "Volume";
    case PortType::Transfer:
      return "TransferFunction";
    case PortType::Environment:
      return "Environment";
    case PortType::Camera:
      return "Camera";
    case PortType::Surfaces:
      return "Surfaces";
    case PortType::Hit:
      return "Hit";
    case PortType::Color:
      return "Color";
    case PortType::Scalar:
      return "Scalar";
    case PortType::Depth:
      return "Depth";
    case PortType::Normal:
      return "Normal";
    case PortType::Position:
      return "Position";
    case PortType::LightCache:
      return "LightCache";
    case PortType::Cut:
      return "Cut";
  }
  return "?";
}

const char* toString(ViewReuse r) {
  switch (r) {
    case ViewReuse::Reset:
      return "reset";
    case ViewReuse::Reproject:
      return "reproject";
    case ViewReuse::Bounded:
      return "bounded";
  }
  return "?";
}

bool isImageType(PortType t) {
  switch (t) {
    case PortType::Color:
    case PortType::Scalar:
    case PortType::Depth:
    case PortType::Normal:
    case PortType::Position:
      return true;
    default:
      return false;
  }
}

bool InputDecl::accepts_(PortType t) const {
  return std::find(accepts.begin(), accepts.end(), t) != accepts.end();
}

const ParamDecl* NodeDecl::param(const std::string& n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

const InputDecl* NodeDecl::input(const std::string& n) const {
  for (const auto& i : inputs)
    if (i.name == n) return &i;
  return nullptr;
}

const OutputDecl* NodeDecl::output(const std::string& n) const {
  const int i = outputIndex(n);
  return i < 0 ? nullptr : &outputs[i];
}

int NodeDecl::outputIndex(const std::string& n) const {
  for (size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].name == n) return static_cast<int>(i);
  return -1;
}

}  // namespace strata
