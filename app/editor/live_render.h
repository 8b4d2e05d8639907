#pragma once
// Keeps rendering whatever the edited graph allows. Each edit hands over the graph; nodes that
// do not compile are set aside with everything downstream of them, the rest runs, and a node
// that fails while running only stops the nodes it feeds. While the user is idle, stochastic
// passes add to their estimates, pass by pass (progressive refinement) up to a cap.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "editor/log_panel.h"
#include "exec/executor.h"

namespace strata::editor {

struct NodeStatus {
  std::string error;       // why this node does not render (compile or run time)
  std::string waitingOn;   // the failed node upstream that keeps it from rendering
  double gpuMs = -1;       // of its last execution
  bool scheduled = false;  // part of what the current view or an Output needs
  double progress = -1;    // 0..1 of a frame in progress over several UI frames; −1: none
};

class LiveRender {
 public:
  LiveRender(GpuServices& gpu, const Registry& reg, Log& log);

  // `revision` identifies the graph's content: a new one means recompile. `viewNode` is kept
  // even when no Output reaches it. `divisor` shrinks every camera's image (1, 2, 4, ...).
  void setGraph(const Graph& g, int revision, const std::string& viewNode, int divisor);
  // One executor run. With `refine`, stochastic passes whose inputs did not change add a
  // pass, until `maxPasses`.
  void render(bool refine);

  const NodeStatus* status(const std::string& id) const;
  // With `denoise`, output(id, port) of a stochastic layer is that layer through a Denoise.
  const std::vector<std::string>& graphErrors() const { return graphErrors_; }
  std::shared_ptr<const Resource> output(const std::string& id, const std::string& port) const;
  int64_t frames(const std::string& id) const { return executor_.frames(id); }
  const std::map<std::string, int64_t>& samplesPerFrame() const { return samples_; }
  int executedLastRun() const { return executedLast_; }
  // The nodes the most recent render that ran anything executed, in order.
  const std::vector<std::string>& lastExecuted() const { return lastExecuted_; }
  int executions(const std::string& id) const { return executor_.executions(id); }
  // True when the last render ran the current graph and had nothing left to refine.
  bool settled() const { return settled_; }
  // True once a render has finished since the graph last changed.
  bool upToDate() const { return rendered_; }
  int revision() const { return revision_; }
  // Forget the graph: the next setGraph recompiles even with an equal revision (a new file).
  void invalidate() {
    compiled_ = false;
    revision_ = -1;
  }
  int64_t maxPasses = 256;  // passes a layer refines after each edit (orbits carry history)
  // GPU time one UI frame gives the passes: a longer frame of a pass is done in chunks over
  // several UI frames (exec/chunked_work.h), with its progress on the node.
  double sliceMs = 100;
  // The pass whose frame is in progress over several UI frames ("" when none), and Stop: the
  // frame in progress is abandoned and refinement waits until go() or the next edit.
  const std::string& inProgress() const { return inProgress_; }
  void stop();
  void go() { stopped_ = false; }
  bool stopped() const { return stopped_; }
  // The viewport's toggle: every stochastic layer the view or a Composite reads goes through a
  // Denoise guided by its pass's hit bundle — in the rendered copy only, never in the graph.
  bool denoise = false;

 private:
  std::string failedUpstream(const std::string& id,
                             const std::map<std::string, std::string>& failed) const;
  void logChanges(const std::map<std::string, NodeStatus>& before);
  // Puts a Denoise behind every stochastic layer the view or a Composite reads (denoise on).
  void insertDenoise(Graph& work, const std::string& viewNode, CompileOptions& opts);

  GpuServices& gpu_;
  const Registry& reg_;
  Log& log_;
  Executor executor_;
  std::map<std::string, NodeStatus> status_;
  std::vector<std::string> graphErrors_, loggedGraphErrors_, lastExecuted_;
  std::map<std::string, int64_t> samples_;
  std::string graphDir_, graphName_;
  int revision_ = -1, divisor_ = 1;
  std::string view_;
  std::map<std::pair<std::string, std::string>, std::string> denoised_;  // layer → its Denoise
  std::map<std::string, int64_t> passesAtEdit_;
  bool compiled_ = false, settled_ = false, rendered_ = false, denoiseCompiled_ = false;
  bool editPending_ = false;
  std::string inProgress_;
  bool stopped_ = false;
  bool toldSliced_ = false;  // the log said once that long frames come in chunks
  int frame_ = 0, executedLast_ = 0;
};

}  // namespace strata::editor
