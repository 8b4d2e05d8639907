#pragma once
// Short constructors for declarations, so each node's declaration reads like its docs.
#include <limits>

#include "graph/node_decl.h"

namespace strata::nodes {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline ParamDecl floatParam(std::string name, double def, std::string doc, double min = -kInf,
                            double max = kInf) {
  return {std::move(name), ParamType::Float, def, std::move(doc), min, max, {}, 0, false};
}
inline ParamDecl intParam(std::string name, int64_t def, std::string doc, double min = -kInf,
                          double max = kInf) {
  return {std::move(name), ParamType::Int, def, std::move(doc), min, max, {}, 0, false};
}
inline ParamDecl boolParam(std::string name, bool def, std::string doc) {
  return {std::move(name), ParamType::Bool, def, std::move(doc), -kInf, kInf, {}, 0, false};
}
inline ParamDecl enumParam(std::string name, std::string def, std::vector<std::string> choices,
                           std::string doc) {
  return {std::move(name),
          ParamType::Enum,
          std::move(def),
          std::move(doc),
          -kInf,
          kInf,
          std::move(choices),
          0,
          false};
}
inline ParamDecl stringParam(std::string name, Value def, std::string doc) {
  return {std::move(name),
          ParamType::String,
          std::move(def),
          std::move(doc),
          -kInf,
          kInf,
          {},
          0,
          false};
}
inline ParamDecl pathParam(std::string name, std::string doc) {
  return {std::move(name), ParamType::Path, Value{}, std::move(doc), -kInf, kInf, {}, 0, false};
}
inline ParamDecl colorParam(std::string name, Value def, std::string doc, double min = 0,
                            double max = kInf) {
  return {
      std::move(name), ParamType::Color, std::move(def), std::move(doc), min, max, {}, 0, false};
}
inline ParamDecl vec3Param(std::string name, Value def, std::string doc, double min = -kInf,
                           double max = kInf) {
  return {std::move(name), ParamType::Vec3, std::move(def), std::move(doc), min, max, {}, 0, false};
}
inline ParamDecl listParam(std::string name, Value def, std::string doc, double min = -kInf,
                           double max = kInf) {
  return {std::move(name),
          ParamType::FloatList,
          std::move(def),
          std::move(doc),
          min,
          max,
          {},
          0,
          false};
}
inline ParamDecl tuplesParam(std::string name, Value def, int size, std::string doc,
                             double min = -kInf, double max = kInf) {
  return {std::move(name),
          ParamType::TupleList,
          std::move(def),
          std::move(doc),
          min,
          max,
          {},
          size,
          false};
}
// Where a stochastic pass's random numbers come from (common/sample_source.glsl).
inline ParamDecl randomParam() {
  return enumParam("random", "paper", {"paper", "independent", "r2"},
                   "paper: the pre-computed vector texture; independent: a hashed generator per "
                   "pixel and sample; r2: the R2 low-discrepancy sequence, rotated per pixel");
}

// The bound on what a view-dependent output keeps across a camera move (ViewReuse::Bounded).
inline ParamDecl viewHistoryParam() {
  return intParam("view_history", 4,
                  "passes of a view-dependent layer's estimate kept across a camera move (the "
                  "editor's, a shot's next frame with reuse; 0 starts it over; more is smoother "
                  "but lets highlights trail)",
                  0, 1 << 20);
}

// A slider range narrower than the valid one (see ParamDecl::uiMin).
inline ParamDecl sliderRange(ParamDecl p, double lo, double hi) {
  p.uiMin = lo;
  p.uiMax = hi;
  return p;
}

inline ParamDecl required(ParamDecl p) {
  p.required = true;
  return p;
}

inline InputDecl inputPort(std::string name, std::vector<PortType> accepts, std::string doc,
                           bool required = true) {
  return {std::move(name), std::move(accepts), std::move(doc), required, false, {}};
}
inline InputDecl multiInput(std::string name, std::vector<PortType> accepts, std::string doc,
                            std::vector<ParamDecl> linkParams) {
  return {std::move(name), std::move(accepts), std::move(doc), false, true, std::move(linkParams)};
}

}  // namespace strata::nodes
