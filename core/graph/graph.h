#pragma once
// The graph as a user wrote it: nodes in file order, parameters as written (defaults are not
// filled in here, so saving writes back only what the user set), links by name.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "anim/animation.h"
#include "graph/diagnostics.h"
#include "graph/value.h"

namespace strata {

struct ParamSpec {
  std::string name;
  Value value;
  SourceLoc loc;
};

// `node` or `node.port`; an empty port means the source's first output.
struct LinkRef {
  std::string node;
  std::string port;
  SourceLoc loc;
  std::string text() const { return port.empty() ? node : node + "." + port; }
  static std::optional<LinkRef> parse(const std::string& text);
};

struct Connection {
  LinkRef from;
  std::vector<ParamSpec> attrs;  // per-link attributes of a multi input (gain, mode, ...)
};

struct InputSpec {
  std::string name;
  std::vector<Connection> links;  // exactly one for a single input
  SourceLoc loc;
};

struct NodeSpec {
  std::string id;
  std::string type;
  SourceLoc loc;
  std::vector<ParamSpec> params;
  std::vector<InputSpec> inputs;

  const ParamSpec* param(const std::string& name) const;
  void setParam(const std::string& name, Value v);
  bool removeParam(const std::string& name);
  const InputSpec* input(const std::string& name) const;
  InputSpec& inputRef(const std::string& name);  // creates it when absent
  bool removeInput(const std::string& name);
};

struct EditorPosition {
  std::string node;
  std::array<double, 2> xy{0, 0};
};

struct Graph {
  int version = 1;
  std::string name;
  std::string file;  // where it was loaded from; relative paths resolve against its folder
  std::vector<NodeSpec> nodes;
  std::vector<EditorPosition> editor;  // ignored by batch rendering
  // The shot (`animation:`): none for a still, which renders exactly as it always has.
  std::optional<anim::Animation> animation;

  NodeSpec* find(const std::string& id);
  const NodeSpec* find(const std::string& id) const;
  int indexOf(const std::string& id) const;
  std::string directory() const;  // folder of `file`, or "." when unsaved
};

constexpr int kGraphFormatVersion = 1;

}  // namespace strata
