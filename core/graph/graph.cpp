#include "graph/graph.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace strata {

static bool validId(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::optional<LinkRef> LinkRef::parse(const std::string& text) {
  LinkRef r;
  const auto dot = text.find('.');
  r.node = text.substr(0, dot);
  if (dot != std::string::npos) r.port = text.substr(dot + 1);
  if (!validId(r.node)) return std::nullopt;
  if (dot != std::string::npos && !validId(r.port)) return std::nullopt;
  return r;
}

const ParamSpec* NodeSpec::param(const std::string& n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

void NodeSpec::setParam(const std::string& n, Value v) {
  for (auto& p : params)
    if (p.name == n) {
      p.value = std::move(v);
      return;
    }
  params.push_back({n, std::move(v), {}});
}

bool NodeSpec::removeParam(const std::string& n) {
  const auto it = std::find_if(params.begin(), params.end(), [&](auto& p) { return p.name == n; });
  if (it == params.end()) return false;
  params.erase(it);
  return true;
}

const InputSpec* NodeSpec::input(const std::string& n) const {
  for (const auto& i : inputs)
    if (i.name == n) return &i;
  return nullptr;
}

InputSpec& NodeSpec::inputRef(const std::string& n) {
  for (auto& i : inputs)
    if (i.name == n) return i;
  inputs.push_back({n, {}, {}});
  return inputs.back();
}

bool NodeSpec::removeInput(const std::string& n) {
  const auto it = std::find_if(inputs.begin(), inputs.end(), [&](auto& i) { return i.name == n; });
  if (it == inputs.end()) return false;
  inputs.erase(it);
  return true;
}

NodeSpec* Graph::find(const std::string& id) {
  for (auto& n : nodes)
    if (n.id == id) return &n;
  return nullptr;
}

const NodeSpec* Graph::find(const std::string& id) const {
  return const_cast<Graph*>(this)->find(id);
}

int Graph::indexOf(const std::string& id) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

std::string Graph::directory() const {
  if (file.empty()) return ".";
  const auto p = std::filesystem::path(file).parent_path();
  return p.empty() ? "." : p.string();
}

}  // namespace strata
