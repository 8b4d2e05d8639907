#include "cli/session.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "batch/jobs_file.h"
#include "cli/commands.h"
#include "graph/compiler.h"
#include "graph/graph_yaml.h"
#include "nodes.h"

namespace strata::app {

std::string shaderDirectory() {
  // Next to the binary first (an installed or carried build), then the source tree.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& rel : {"shaders", "../shaders", "../share/strata/shaders"}) {
      const auto p = exe.parent_path() / rel;
      if (std::filesystem::exists(p / "first_hit.comp")) return p.string();
    }
  }
  return STRATA_SHADER_DIR;
}

std::optional<Graph> loadForRun(const std::string& path, const GraphOptions& opts) {
  const Registry& reg = builtinRegistry();
  Diagnostics diags;
  Graph g = loadGraphFile(path, reg, diags);
  if (diags.ok()) {
    for (const auto& s : opts.sets)
      if (auto e = applyOverride(g, reg, s); !e.empty()) diags.error({path, 0, 0}, "", e);
    if (!opts.size.empty()) {
      // The jobs file's own reader of WxH (same limits; no std::stoll to throw on 20 digits).
      int w = 0, h = 0;
      if (!batch::parseSize(opts.size, w, h)) {
        diags.error({path, 0, 0}, "",
                    "--size expects WxH (1..16384 each), got '" + opts.size + "'");
      } else {
        for (auto& n : g.nodes)
          if (n.type == "Camera") {
            n.setParam("width", int64_t(w));
            n.setParam("height", int64_t(h));
          }
      }
    }
  }
  if (diags.ok()) compileGraph(g, reg, diags);
  if (!diags.ok()) {
    std::cerr << diags.str();
    return std::nullopt;
  }
  return g;
}

std::unique_ptr<GpuSession> GpuSession::open() {
  auto s = std::unique_ptr<GpuSession>(new GpuSession());
  try {
#ifdef NDEBUG
    const bool debug = std::getenv("STRATA_GL_DEBUG") != nullptr;
#else
    const bool debug = true;
#endif
    s->ctx_ = gl::HeadlessContext::create(debug);
  } catch (const std::exception& e) {
    std::cerr << "strata: " << e.what() << "\n";
    return nullptr;
  }
  s->gpu_ = std::make_unique<GpuServices>(shaderDirectory(), s->ctx_->info());
  return s;
}

void addWorkBudgetOptions(CLI::App* cmd, WorkBudget& budget) {
  cmd->add_option("--loop-budget", budget.loopPasses,
                  "loop passes one shader invocation may run per dispatch (default " +
                      std::to_string(WorkBudget::kDefaultLoopPasses) +
                      "; bounded by the driver's limit, see strata info)")
      ->check(CLI::Range(int64_t(16), int64_t(1) << 31));
  cmd->add_option("--dispatch-budget", budget.dispatchPasses,
                  "loop passes one dispatch may run, all invocations together (default 2^30)")
      ->check(CLI::Range(int64_t(1) << 12, int64_t(1) << 40));
}

std::string checkRenamed(const std::vector<RenamedOption>& options) {
  for (const auto& o : options)
    if (o.old->count() > 0 && o.now->count() > 0)
      return o.oldName + " and " + o.name + " are one option (" + o.oldName +
             " is its old name): give " + o.name + " only";
  for (const auto& o : options)
    if (o.old->count() > 0)
      std::cerr << "note: " << o.oldName << " is now " << o.name << " (" << o.meaning << "); "
                << o.oldName << " still works\n";
  return "";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

Graph withoutOutputs(const Graph& g) {
  const Registry& reg = builtinRegistry();
  Graph c = g;
  std::erase_if(c.nodes, [&](const NodeSpec& n) {
    const NodeDecl* d = reg.find(n.type);
    return d && d->category == NodeCategory::Output;
  });
  return c;
}

RunSettings runSettingsFor(const Graph& g, uint32_t seed, const std::string& outputDir) {
  RunSettings rs;
  rs.seed = seed;
  rs.graphDir = g.directory();
  rs.outputDir = outputDir;
  rs.graphName = g.name;
  return rs;
}

void printTimings(const RunReport& r) {
  std::printf("    %-16s %-18s %10s %10s\n", "node", "type", "gpu ms", "cpu ms");
  double gpu = 0, cpu = 0;
  for (const auto& n : r.nodes) {
    if (n.executed)
      std::printf("    %-16s %-18s %10.2f %10.2f\n", n.id.c_str(), n.type.c_str(), n.gpuMs,
                  n.cpuMs);
    else
      std::printf("    %-16s %-18s %10s %10s\n", n.id.c_str(), n.type.c_str(), "cached", "-");
    gpu += n.gpuMs;
    cpu += n.cpuMs;
  }
  std::printf("    %-16s %-18s %10.2f %10.2f\n", "total", "", gpu, cpu);
}

}  // namespace strata::app
