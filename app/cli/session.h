#pragma once
// What every command needs: the registry, a graph loaded with its diagnostics, and (only for
// commands that draw) one headless GL context shared by the whole batch.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "exec/executor.h"
#include "exec/gpu_services.h"
#include "gl/context.h"
#include "graph/graph.h"

namespace strata::app {

struct GraphOptions {
  std::vector<std::string> sets;  // node.param=value
  std::string size;               // WxH, applied to every Camera
};

// Loads, applies overrides, compiles. Returns nullopt and prints every error when it fails.
std::optional<Graph> loadForRun(const std::string& path, const GraphOptions& opts);

class GpuSession {
 public:
  // Prints one clear line and returns null when no GL context can be had.
  static std::unique_ptr<GpuSession> open();
  GpuServices& gpu() { return *gpu_; }
  const gl::ContextInfo& info() const { return ctx_->info(); }

 private:
  std::unique_ptr<gl::HeadlessContext> ctx_;
  std::unique_ptr<GpuServices> gpu_;
};

// Run settings for a loaded graph: its folder for inputs, `outputDir` for outputs.
RunSettings runSettingsFor(const Graph& g, uint32_t seed, const std::string& outputDir);

// The middle value (upper middle for an even count); 0 for none. Benchmarks report it.
double median(std::vector<double> v);

// The graph without its Output nodes: benchmarks measure passes, not file writing.
Graph withoutOutputs(const Graph& g);

std::string shaderDirectory();
void printTimings(const RunReport& r);

}  // namespace strata::app
