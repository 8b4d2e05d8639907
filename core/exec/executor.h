#pragma once
// Runs a compiled graph. Each node's result is cached under a hash of its parameters, its
// inputs' versions and the run settings it depends on: a second run with nothing changed does
// no GPU work, and an edit re-runs only the nodes it reaches (Inviwo-style invalidation).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "exec/gpu_services.h"
#include "exec/node_impl.h"
#include "graph/compiler.h"
#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

struct NodeTiming {
  std::string id, type;
  bool executed = false;
  double gpuMs = 0;  // GL timer query around the node's work
  double cpuMs = 0;  // wall time on the host, uploads and file writes included
};

struct RunReport {
  std::vector<NodeTiming> nodes;  // in execution order, cached ones included
  int executed = 0;
  std::vector<std::string> files;
  std::map<std::string, int64_t> samples;
  std::map<std::string, std::string> notes;  // "vol.orientation" → "RAS" (ExecContext::reportNote)
  std::vector<std::string> warnings;         // from the nodes that ran this time
  // With RunSettings::continueOnError: nodes that threw (id → message), and nodes not run
  // because something upstream failed.
  std::map<std::string, std::string> failed;
  std::vector<std::string> skipped;
  // With RunSettings::sliceMs: the pass that used up the slice (its fraction of the frame's
  // chunks done); it resumes at the next run, and nothing after it ran in this one.
  std::string suspended;
  double suspendedFraction = 0;
};

class Executor {
 public:
  Executor(GpuServices& gpu, const Registry& reg) : gpu_(gpu), reg_(reg) {}

  // Compiles `g`; throws Error with every diagnostic when it does not compile. Results of
  // nodes whose id and type survive are kept, and stay valid while their key does.
  void setGraph(Graph g, const CompileOptions& options = {});
  const Graph& graph() const { return graph_; }
  const CompiledGraph& compiled() const { return compiled_; }

  // Throws Error (with the node's id) when a node fails; earlier results stay cached.
  RunReport run(const RunSettings& settings);

  int executions(const std::string& id) const;  // since the node was first seen
  std::shared_ptr<const Resource> output(const std::string& id, const std::string& port) const;
  int64_t frames(const std::string& id) const;  // frames in a stochastic node's estimate

 private:
  struct NodeState {
    std::string type;
    std::unique_ptr<NodeImpl> impl;
    uint64_t key = 0, sceneKey = 0;
    bool valid = false;
    int64_t version = 0;
    int executions = 0;
    std::map<std::string, std::shared_ptr<const Resource>> outputs;
    std::map<std::string, int64_t> samples;
    std::map<std::string, std::string> notes;
    int lastFrame = 0;
    int64_t frames = 0;  // in the running estimate (stochastic nodes)
    // A node that failed is not retried until its key changes (continueOnError runs).
    uint64_t failedKey = 0;
    std::string failure;
  };

  // The cache key, and the scene key: the same with every declared view parameter left out
  // and inputs named by their own scene keys, so two results with equal scene keys differ at
  // most in the view they were rendered from.
  struct Keys {
    uint64_t key = 0, scene = 0;
  };
  Keys nodeKey(const CompiledNode& cn, const RunSettings& s) const;

  GpuServices& gpu_;
  const Registry& reg_;
  Graph graph_;
  CompiledGraph compiled_;
  std::map<std::string, NodeState> states_;
};

}  // namespace strata
