#pragma once
// The pass contract: a node type's behaviour behind its declaration. `execute` reads inputs
// and parameters through the context and publishes its outputs; the executor decides when.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "exec/accumulator.h"
#include "exec/gpu_services.h"
#include "exec/resources.h"
#include "exec/work_observer.h"
#include "exec/work_plan.h"
#include "graph/graph.h"
#include "graph/node_decl.h"
#include "graph/param_view.h"

namespace strata {

struct RunSettings {
  uint32_t seed = 1;
  // Progressive rendering: a stochastic pass whose inputs and parameters are unchanged adds
  // this frame's samples to its running estimate when `frame` differs from its last one.
  int frame = 0;
  // Batch items rendered one after another: a stochastic pass whose key is unchanged keeps an
  // estimate of exactly this many frames (a gain sweep renders its passes once), adds frames to
  // one with fewer, and starts over from one with more. 0: accumulate on every new `frame`.
  int64_t frameTarget = 0;
  bool writeOutputs = true;    // false: Output nodes wait (intermediate progressive frames)
  std::string graphDir = ".";  // relative input paths resolve here
  std::string outputDir;       // relative output paths resolve here ("" = graphDir)
  std::string graphName;
  // The editor keeps drawing what it can: a node that fails is reported, not thrown, and only
  // the nodes downstream of it wait.
  bool continueOnError = false;
  // Interactive use (the editor, a progressive orbit): when only the camera moved, stochastic
  // passes carry their estimates to the new view as their outputs declare (ViewReuse). Off for
  // batch renders, so an item's result never depends on what was rendered before it.
  bool reuseAcrossViews = false;
  // Reuse along a shot (render --shot with its `reuse`): each new frame of the shot carries
  // every estimate that may be carried (ViewReuse) to the frame's view, with at most this many
  // passes of history surviving (so a frame weighs its recent past, and noise neither sticks
  // nor restarts), and starts the others over; 0: off. `shotFrameStart` marks the first pass
  // of each frame after the first (a still camera's next frame is then a carry of its own).
  int shotHistory = 0;
  bool shotFrameStart = false;
  // Reuse along a shot: this pass's index in the whole shot (anim::shotPass), which stochastic
  // passes draw their samples by instead of their running count, so a frame's new samples are
  // the same in whichever range or shard renders it, and a pass that starts over on each frame
  // still draws new ones (with its running count it would draw the first pass's every frame:
  // noise stuck to the screen). -1: the running count (stills, progressive renders, the editor).
  int64_t shotPass = -1;
  // How long one dispatch may run (exec/work_plan.h), bounded by the driver's measured loop
  // limit unless clampWorkToDriver is off (tests that force a cut). A cut found is split
  // smaller and the frame redone unless splitCutWork is off.
  WorkBudget work;
  bool clampWorkToDriver = true;
  bool splitCutWork = true;
  // Progress and cancel between chunks (the command line, the editor); null: none.
  WorkObserver* observer = nullptr;
  // The editor's responsiveness: > 0 lets a run stop between chunks once it has run this many
  // milliseconds (measured, so only for interactive use: batch results never depend on it);
  // the pass is suspended and resumes at the next run (ExecContext::frameKey).
  double sliceMs = 0;
  // More facts for every file written, as strata:KEY header attributes: a shot's frame and
  // each track's value at it.
  std::vector<std::pair<std::string, std::string>> header;
};

struct LinkInput {
  std::shared_ptr<const Resource> value;
  PortType type{};
  std::string sourceNode, sourcePort;  // the port's real name, also for a bare `node` link
  ParamView attrs;                     // per-link attributes (multi inputs)
};

class ExecContext {
 public:
  ExecContext(const NodeSpec& spec, const NodeDecl& decl, GpuServices& gpu, const RunSettings& run,
              std::map<std::string, std::vector<LinkInput>> inputs,
              const std::map<std::string, int64_t>& upstreamSamples)
      : spec_(spec),
        decl_(decl),
        params_(decl.params, spec.params),
        gpu_(gpu),
        run_(run),
        inputs_(std::move(inputs)),
        upstreamSamples_(upstreamSamples) {}

  const std::string& id() const { return spec_.id; }
  const ParamView& params() const { return params_; }
  GpuServices& gpu() { return gpu_; }
  const RunSettings& run() const { return run_; }
  // Frames already in a stochastic pass's running estimate: 0 means start over. Also the
  // index of the frame being rendered, so a result depends only on (seed, frame count).
  int64_t accumulatedFrames() const { return accumulated_; }
  // The index this pass draws its samples by (RunSettings::shotPass, else the running count).
  int64_t sampleIndex() const { return run_.shotPass >= 0 ? run_.shotPass : accumulated_; }
  void setAccumulatedFrames(int64_t n) { accumulated_ = n; }
  // True when the estimate so far was made from another view of the same scene: only
  // parameters that a node declares as view parameters changed upstream (NodeDecl::viewParams).
  bool viewMoved() const { return viewMoved_; }
  void setViewMoved(bool moved) { viewMoved_ = moved; }
  // Which frame of which estimate this execution computes (the node's cache key, its frames so
  // far, the view move): a pass suspended between chunks resumes only the same frame.
  uint64_t frameKey() const { return frameKey_; }
  void setFrameKey(uint64_t k) { frameKey_ = k; }
  // When the run's time slice ends (RunSettings::sliceMs); the epoch when it has none.
  std::chrono::steady_clock::time_point sliceEnd() const { return sliceEnd_; }
  void setSliceEnd(std::chrono::steady_clock::time_point t) { sliceEnd_ = t; }
  // How the next frame of `output` joins its running estimate, from the run state and the
  // output's declared ViewReuse: what a pass hands its Accumulator.
  History history(const std::string& output) const;

  // A single input, or null when an optional input is not connected. Throws on a type mix-up.
  template <typename T>
  std::shared_ptr<const T> input(const std::string& name) const {
    const auto it = inputs_.find(name);
    if (it == inputs_.end() || it->second.empty()) return nullptr;
    auto v = std::dynamic_pointer_cast<const T>(it->second.front().value);
    if (!v) fail("input '" + name + "' carries an unexpected resource");
    return v;
  }
  template <typename T>
  std::shared_ptr<const T> required(const std::string& name) const {
    auto v = input<T>(name);
    if (!v) fail("input '" + name + "' is not connected");
    return v;
  }
  const std::vector<LinkInput>& inputs(const std::string& name) const;

  void setOutput(const std::string& name, std::shared_ptr<const Resource> value);
  const std::map<std::string, std::shared_ptr<const Resource>>& outputs() const { return outputs_; }

  // Sample counts this node used, for headers and reports ("beauty.diffuse_samples" → 8).
  void reportSamples(const std::string& what, int64_t n) { samples_[spec_.id + "." + what] = n; }
  const std::map<std::string, int64_t>& samples() const { return samples_; }
  const std::map<std::string, int64_t>& upstreamSamples() const { return upstreamSamples_; }
  void reportFile(const std::string& path) { files_.push_back(path); }
  // Facts for the render report and the EXR header ("vol.orientation" → "RAS"), and warnings
  // about sound data a user should still see (the render report, the editor's log).
  void reportNote(const std::string& what, const std::string& value) {
    notes_[spec_.id + "." + what] = value;
  }
  const std::map<std::string, std::string>& notes() const { return notes_; }
  void reportWarning(const std::string& text) {
    warnings_.push_back("node '" + spec_.id + "': " + text);
  }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // The notes of every node run before this one (Output writes them into its header).
  const std::map<std::string, std::string>& upstreamNotes() const {
    static const std::map<std::string, std::string> none;
    return upstreamNotes_ ? *upstreamNotes_ : none;
  }
  void setUpstreamNotes(const std::map<std::string, std::string>* n) { upstreamNotes_ = n; }
  const std::vector<std::string>& files() const { return files_; }

  std::string resolveInputPath(const std::string& p) const;
  std::string resolveOutputPath(const std::string& p) const;

  [[noreturn]] void fail(const std::string& message) const;

 private:
  const NodeSpec& spec_;
  const NodeDecl& decl_;
  ParamView params_;
  GpuServices& gpu_;
  const RunSettings& run_;
  std::map<std::string, std::vector<LinkInput>> inputs_;
  std::map<std::string, std::shared_ptr<const Resource>> outputs_;
  std::map<std::string, int64_t> samples_;
  const std::map<std::string, int64_t>& upstreamSamples_;
  std::vector<std::string> files_;
  std::map<std::string, std::string> notes_;
  std::vector<std::string> warnings_;
  const std::map<std::string, std::string>* upstreamNotes_ = nullptr;
  int64_t accumulated_ = 0;
  bool viewMoved_ = false;
  uint64_t frameKey_ = 0;
  std::chrono::steady_clock::time_point sliceEnd_{};
};

class NodeImpl {
 public:
  virtual ~NodeImpl() = default;
  virtual void execute(ExecContext& ctx) = 0;
};

}  // namespace strata
