#pragma once
// The one code path that changes a graph: the editor, scripts and `--set` all go through it, so
// every change is checked the same way and can be undone. Each command either applies whole or
// returns an error and changes nothing. Undo keeps snapshots (graphs are small) and merges
// consecutive edits of one value, so dragging a slider is one undo step.
#include <array>
#include <string>
#include <vector>

#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

class GraphEditor {
 public:
  GraphEditor(Graph g, const Registry& reg) : graph_(std::move(g)), reg_(reg) {}
  const Graph& graph() const { return graph_; }

  // Every command returns "" on success or what was wrong.
  std::string addNode(const std::string& type, const std::string& id,
                      std::array<double, 2> xy = {0, 0});
  std::string removeNode(const std::string& id);  // and every link to it
  std::string renameNode(const std::string& id, const std::string& newId);
  // A single input is replaced; a list input gets the link appended.
  std::string connect(const std::string& node, const std::string& input, const std::string& from);
  std::string disconnect(const std::string& node, const std::string& input, int index = 0);
  std::string setParam(const std::string& node, const std::string& param,
                       const std::string& yamlValue);
  std::string resetParam(const std::string& node, const std::string& param);  // back to default
  std::string setLinkAttr(const std::string& node, const std::string& input, int index,
                          const std::string& attr, const std::string& yamlValue);
  std::string moveLink(const std::string& node, const std::string& input, int from, int to);
  std::string moveNode(const std::string& id, std::array<double, 2> xy);

  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  bool undo();
  bool redo();
  bool dirty() const { return revision_ != savedRevision_; }
  void markSaved() { savedRevision_ = revision_; }

 private:
  struct Step {
    Graph before;
    std::string mergeKey;  // consecutive steps with the same non-empty key merge
    int revision;
  };
  std::string commit(Graph next, const std::string& mergeKey);
  const NodeDecl* declOf(const std::string& id, std::string& error) const;

  Graph graph_;
  const Registry& reg_;
  std::vector<Step> undo_, redo_;
  int revision_ = 0, savedRevision_ = 0, nextRevision_ = 1;
};

}  // namespace strata
