#pragma once
// The one code path that changes a graph: the editor, scripts and `--set` all go through it, so
// every change is checked the same way and can be undone. Each command either applies whole or
// returns an error and changes nothing. Undo keeps snapshots (graphs are small) and merges
// consecutive edits of one value, so dragging a slider is one undo step.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

class GraphEditor {
 public:
  GraphEditor(Graph g, const Registry& reg) : graph_(std::move(g)), reg_(&reg) {}
  const Graph& graph() const { return graph_; }

  // Every command returns "" on success or what was wrong.
  std::string addNode(const std::string& type, const std::string& id,
                      std::array<double, 2> xy = {0, 0});
  std::string removeNode(const std::string& id);  // and every link to it
  std::string renameNode(const std::string& id, const std::string& newId);
  // Why `from` cannot feed node.input ("" when it can): unknown names, port types, a node
  // feeding itself, or a link that would close a cycle. The canvas asks while a link is dragged.
  std::string canConnect(const std::string& node, const std::string& input,
                         const std::string& from) const;
  // A single input is replaced; a list input gets the link appended.
  std::string connect(const std::string& node, const std::string& input, const std::string& from);
  std::string disconnect(const std::string& node, const std::string& input, int index = 0);
  std::string setParam(const std::string& node, const std::string& param,
                       const std::string& yamlValue);
  std::string resetParam(const std::string& node, const std::string& param);  // back to default
  std::string setLinkAttr(const std::string& node, const std::string& input, int index,
                          const std::string& attr, const std::string& yamlValue);
  std::string resetLinkAttr(const std::string& node, const std::string& input, int index,
                            const std::string& attr);  // back to the declared default
  std::string moveLink(const std::string& node, const std::string& input, int from, int to);
  // What `--set` and jobs files change, named as text: `node.param`, or an attribute of one link
  // of a list input (a Composite's layer) as `node.input.N.attr` (the editor's script targets),
  // `node.input[N].attr`, or by the link's source, `node.input[src.port].attr` or
  // `node.input[src].attr` (when `src` feeds several links, the error lists them).
  // One element of a list parameter, `node.param[i]` (a Surfaces node's second `kd`, `kd[1]`):
  // a list of one value (one for every surface) is first spread to as many as the node's
  // longest list has.
  std::string setByName(const std::string& target, const std::string& yamlValue);
  std::string setListElement(const std::string& node, const std::string& param, int index,
                             const std::string& yamlValue);
  // What a name setByName accepts points at: a parameter (an element of a list one when
  // element >= 0) or the attribute of link `link` of a list input.
  struct Target {
    std::string node, param, input, attr;
    int element = -1, link = -1;
    bool operator==(const Target&) const = default;
  };
  std::string resolveTarget(const std::string& name, Target& out) const;

  // The shot's keys (graph/animation_edit.h), each one undo step; dragging a keyed value's
  // slider merges into one step per key. `target` is a track's name as --set spells it.
  std::string setKey(const std::string& target, int64_t frame, const std::string& yamlValue);
  std::string removeKey(const std::string& target, int64_t frame);
  std::string moveKey(const std::string& target, int64_t from, int64_t to);
  std::string setKeyInterpolation(const std::string& target, int64_t frame,
                                  const std::string& interp, const std::string& ease);
  // Keys the Camera `camera`'s pose (its azimuth, elevation, distance and target as `values`,
  // name to YAML) at `frame` on its `CAM.pose` track.
  std::string setPoseKey(const std::string& camera, int64_t frame,
                         const std::vector<std::pair<std::string, std::string>>& values);
  std::string setShotFrames(int64_t first, int64_t last, double fps);
  // The track that keys `t` (whatever name the file gave it: by index or by source), or "".
  std::string trackFor(const Target& t) const;
  std::string moveNode(const std::string& id, std::array<double, 2> xy);

  // An id for a new node of `type` that no node has yet: "ambientocclusion", "...2", ...
  std::string freshId(const std::string& type) const;

  // Commands between begin and end are one undo step (moving a selection of nodes, a camera
  // orbit drag). Groups do not nest; end without begin does nothing.
  void beginGroup();
  void endGroup();
  // The last step takes no more merges: the slider was released, the next drag is its own step.
  void sealStep() {
    if (!undo_.empty()) undo_.back().mergeKey.clear();
  }
  // Changes with every edit, undo and redo: what a view compares to know it must refresh.
  int revision() const { return revision_; }
  // Where the graph lives (after Save As). Not an edit: nothing to undo.
  void setFile(const std::string& path) { graph_.file = path; }
  // Replaces the whole graph in one undoable step (restoring a recovery file).
  std::string replaceGraph(Graph g);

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
  // The link `selector` (an index or a source `node[.port]`) picks on node.input, or an error.
  std::string resolveLink(const std::string& node, const std::string& input,
                          const std::string& selector, int& index) const;

  Graph graph_;
  const Registry* reg_;
  std::vector<Step> undo_, redo_;
  int revision_ = 0, savedRevision_ = 0, nextRevision_ = 1;
  std::string groupKey_;
  int groups_ = 0;
};

}  // namespace strata
