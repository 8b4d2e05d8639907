#include "editor/live_render.h"

#include <algorithm>
#include <set>

#include "graph/compiler.h"
#include "graph/param_view.h"

namespace strata::editor {

namespace {

// Removes `ids` and, transitively, every node that links to a removed one; `waiting` learns
// which failed node each downstream node waits for.
void removeWithDownstream(Graph& g, const std::set<std::string>& ids,
                          std::map<std::string, std::string>& waiting) {
  std::map<std::string, std::string> gone;  // removed id → the failed node behind it
  for (const auto& id : ids) gone[id] = id;
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& n : g.nodes) {
      if (gone.count(n.id)) continue;
      for (const auto& in : n.inputs)
        for (const auto& c : in.links)
          if (const auto it = gone.find(c.from.node); it != gone.end() && !gone.count(n.id)) {
            gone[n.id] = it->second;
            waiting[n.id] = it->second;
            changed = true;
          }
    }
  }
  std::erase_if(g.nodes, [&](const NodeSpec& n) { return gone.count(n.id) > 0; });
}

}  // namespace

std::string LiveRender::failedUpstream(const std::string& id,
                                       const std::map<std::string, std::string>& failed) const {
  std::vector<std::string> stack{id};
  std::set<std::string> seen;
  while (!stack.empty()) {
    const std::string n = stack.back();
    stack.pop_back();
    if (n != id && failed.count(n)) return n;
    if (!seen.insert(n).second) continue;
    if (const NodeSpec* spec = executor_.graph().find(n))
      for (const auto& in : spec->inputs)
        for (const auto& c : in.links) stack.push_back(c.from.node);
  }
  return "";
}

LiveRender::LiveRender(GpuServices& gpu, const Registry& reg, Log& log)
    : gpu_(gpu), reg_(reg), log_(log), executor_(gpu, reg) {}

void LiveRender::insertDenoise(Graph& work, const std::string& viewNode, CompileOptions& opts) {
  denoised_.clear();
  // A stochastic pass's Color or Scalar output, and the hit bundle its pass reads: what a
  // Denoise of it needs. Returns the port's real name, or "" when it is not such a layer.
  auto layer = [&](const std::string& node, const std::string& port, LinkRef& hit) {
    const NodeSpec* n = work.find(node);
    const NodeDecl* d = n ? reg_.find(n->type) : nullptr;
    if (!d || !d->stochastic) return std::string();
    const OutputDecl* o =
        port.empty() ? (d->outputs.empty() ? nullptr : &d->outputs.front()) : d->output(port);
    const InputSpec* h = n->input("hit");
    if (!o || (o->type != PortType::Color && o->type != PortType::Scalar) || !h || h->links.empty())
      return std::string();
    hit = h->links.front().from;
    return o->name;
  };
  std::vector<NodeSpec> added;
  auto denoiseOf = [&](const std::string& node, const std::string& port) -> std::string {
    LinkRef hit;
    const std::string name = layer(node, port, hit);
    if (name.empty()) return "";
    const auto key = std::make_pair(node, name);
    if (const auto it = denoised_.find(key); it != denoised_.end()) return it->second;
    NodeSpec dn;
    dn.id = "__denoised_" + node + "_" + name;
    dn.type = "Denoise";
    dn.inputRef("layer").links.push_back({LinkRef{node, name, {}}, {}});
    dn.inputRef("hit").links.push_back({hit, {}});
    added.push_back(dn);
    denoised_[key] = dn.id;
    return dn.id;
  };
  // Composite stacks read the denoised layers; nodes are added after the walk.
  for (auto& n : work.nodes) {
    if (n.type != "Composite") continue;
    for (auto& in : n.inputs)
      if (in.name == "layers")
        for (auto& c : in.links)
          if (const std::string dn = denoiseOf(c.from.node, c.from.port); !dn.empty())
            c.from = LinkRef{dn, "image", c.from.loc};
  }
  // The viewed node's own layers, whichever port the viewport shows.
  if (const NodeSpec* v = work.find(viewNode))
    if (const NodeDecl* d = reg_.find(v->type))
      for (const auto& o : d->outputs)
        if (const std::string dn = denoiseOf(viewNode, o.name); !dn.empty())
          opts.roots.push_back(dn);
  for (auto& n : added) work.nodes.push_back(std::move(n));
}

void LiveRender::setGraph(const Graph& g, int revision, const std::string& viewNode, int divisor) {
  if (revision == revision_ && viewNode == view_ && divisor == divisor_ &&
      denoise == denoiseCompiled_)
    return;
  denoiseCompiled_ = denoise;
  rendered_ = false;
  const auto before = status_;
  revision_ = revision;
  view_ = viewNode;
  divisor_ = std::max(1, divisor);
  graphDir_ = g.directory();
  graphName_ = g.name;
  status_.clear();
  graphErrors_.clear();

  Graph work = g;
  for (auto& n : work.nodes) {
    if (n.type != "Camera" || divisor_ == 1) continue;
    const NodeDecl* d = reg_.find(n.type);
    const ParamView p(d->params, n.params);
    n.setParam("width", std::max<int64_t>(1, p.integer("width") / divisor_));
    n.setParam("height", std::max<int64_t>(1, p.integer("height") / divisor_));
  }
  CompileOptions opts;
  opts.requireOutput = false;
  if (!viewNode.empty()) opts.roots = {viewNode};
  if (denoise)
    insertDenoise(work, viewNode, opts);
  else
    denoised_.clear();
  editPending_ = true;  // the next render sets where each pass's refinement starts
  stopped_ = false;     // an edit is a new thing to render

  std::map<std::string, std::string> waiting;
  compiled_ = false;
  for (int attempt = 0; attempt < 64 && !work.nodes.empty(); ++attempt) {
    Diagnostics d;
    compileGraph(work, reg_, d, opts);
    if (d.ok()) {
      compiled_ = true;
      break;
    }
    std::set<std::string> failing;
    for (const auto& item : d.items()) {
      if (item.node.empty()) {
        graphErrors_.push_back(item.format());
        continue;
      }
      auto& e = status_[item.node].error;
      e += (e.empty() ? "" : "\n") + item.message;
      failing.insert(item.node);
    }
    if (failing.empty()) break;  // graph-level problem: nothing can be set aside to fix it
    // What feeds a set-aside node still runs, so its own problems show up too.
    for (const auto& id : failing)
      if (const NodeSpec* n = work.find(id))
        for (const auto& in : n->inputs)
          for (const auto& c : in.links)
            if (!failing.count(c.from.node)) opts.roots.push_back(c.from.node);
    removeWithDownstream(work, failing, waiting);
  }
  for (const auto& [id, src] : waiting) status_[id].waitingOn = src;
  if (compiled_) {
    try {
      executor_.setGraph(std::move(work), opts);
      for (const auto& cn : executor_.compiled().order)
        status_[executor_.graph().nodes[cn.node].id].scheduled = true;
    } catch (const std::exception& e) {
      compiled_ = false;
      graphErrors_.push_back(e.what());
    }
  }
  // Timings survive an edit: they describe the node's last run, which the cache still holds.
  for (const auto& [id, st] : before)
    if (st.gpuMs >= 0 && status_.count(id) && status_[id].error.empty())
      status_[id].gpuMs = st.gpuMs;
  logChanges(before);
  settled_ = false;
}

void LiveRender::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (!inProgress_.empty()) {
    const NodeStatus& st = status_[inProgress_];
    log_.info("stopped: " + inProgress_ + " at " + std::to_string(int(100 * st.progress)) +
              "% of its pass; refinement waits (Go on, or any edit, renders again)");
    status_[inProgress_].progress = -1;
    inProgress_.clear();
  } else {
    log_.info("stopped: refinement waits (Go on, or any edit, renders again)");
  }
}

void LiveRender::render(bool refine) {
  executedLast_ = 0;
  if (stopped_) {
    settled_ = rendered_ = true;
    return;
  }
  if (!compiled_) {
    settled_ = rendered_ = true;
    return;
  }
  bool room = false;
  for (const auto& cn : executor_.compiled().order) {
    const std::string& id = executor_.graph().nodes[cn.node].id;
    if (cn.decl->stochastic && executor_.frames(id) < passesAtEdit_[id] + maxPasses) room = true;
  }
  // A frame in progress is finished first: the passes before it keep theirs meanwhile.
  if (refine && room && inProgress_.empty()) ++frame_;
  RunSettings rs;
  rs.seed = 1;
  rs.frame = frame_;
  rs.writeOutputs = false;
  rs.graphDir = graphDir_;
  rs.graphName = graphName_;
  rs.continueOnError = true;
  rs.reuseAcrossViews = true;  // an orbit keeps what the passes' outputs may carry across
  // A UI frame's worth of GPU time, in dispatches short enough to stop between.
  rs.sliceMs = sliceMs;
  rs.work.dispatchPasses = int64_t(1) << 22;
  const auto before = status_;
  RunReport r;
  try {
    r = executor_.run(rs);
  } catch (const std::exception& e) {  // not a node's failure: the executor itself
    graphErrors_.push_back(e.what());
    compiled_ = false;
    settled_ = rendered_ = true;
    logChanges(before);
    return;
  }
  executedLast_ = r.executed;
  if (!inProgress_.empty() && inProgress_ != r.suspended) status_[inProgress_].progress = -1;
  inProgress_ = r.suspended;
  if (!inProgress_.empty()) {
    status_[inProgress_].progress = r.suspendedFraction;
    if (!toldSliced_)
      log_.info(inProgress_ +
                ": a pass of it takes longer than a UI frame, so it renders in "
                "chunks over several (its progress on the node; Stop in the viewport)");
    toldSliced_ = true;
  }
  // Refinement goes on for maxPasses after each edit: from one pass after a reset, from what
  // an orbit carried across after a camera move.
  if (editPending_) {
    editPending_ = false;
    passesAtEdit_.clear();
    for (const auto& cn : executor_.compiled().order) {
      const std::string& id = executor_.graph().nodes[cn.node].id;
      passesAtEdit_[id] = std::max<int64_t>(0, executor_.frames(id) - 1);
    }
  }
  if (r.executed > 0) {
    lastExecuted_.clear();
    for (const auto& t : r.nodes)
      if (t.executed) lastExecuted_.push_back(t.id);
  }
  rendered_ = true;
  for (const auto& t : r.nodes)
    if (t.executed) status_[t.id].gpuMs = t.gpuMs;
  for (const auto& [id, msg] : r.failed) {
    status_[id].error = msg;
    status_[id].gpuMs = -1;
  }
  for (const auto& id : r.skipped) status_[id].waitingOn = failedUpstream(id, r.failed);
  for (const auto& [k, v] : r.samples) samples_[k] = v;
  // Warnings about sound data (a volume's header ITK had to interpret): once per run of the node.
  for (const auto& w : r.warnings) log_.add(LogLevel::Warning, w);
  settled_ = r.executed == 0 || !(refine && room);
  if (!r.failed.empty()) settled_ = true;
  if (!r.suspended.empty()) settled_ = false;  // the rest of the frame comes next UI frame
  logChanges(before);
}

void LiveRender::logChanges(const std::map<std::string, NodeStatus>& before) {
  for (const auto& [id, st] : status_) {
    const auto it = before.find(id);
    if (!st.error.empty() && (it == before.end() || it->second.error != st.error))
      log_.error(id + ": " + st.error);
  }
  if (graphErrors_ != loggedGraphErrors_)
    for (const auto& e : graphErrors_) log_.error(e);
  loggedGraphErrors_ = graphErrors_;
}

const NodeStatus* LiveRender::status(const std::string& id) const {
  const auto it = status_.find(id);
  return it == status_.end() ? nullptr : &it->second;
}

std::shared_ptr<const Resource> LiveRender::output(const std::string& id,
                                                   const std::string& port) const {
  if (!denoised_.empty()) {
    std::string name = port;
    if (name.empty())
      if (const NodeSpec* n = executor_.graph().find(id))
        if (const NodeDecl* d = reg_.find(n->type); d && !d->outputs.empty())
          name = d->outputs.front().name;
    if (const auto it = denoised_.find({id, name}); it != denoised_.end())
      if (auto r = executor_.output(it->second, "image")) return r;
  }
  return executor_.output(id, port);
}

}  // namespace strata::editor
