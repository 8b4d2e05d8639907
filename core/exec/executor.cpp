#include "exec/executor.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>

#include "gl/objects.h"
#include "graph/param_view.h"

namespace strata {

namespace {

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

// Appends `name=value;` for each parameter; those in `skip` (view parameters, for the scene
// key) are left out.
void appendParams(std::string& k, const std::vector<ParamDecl>& decls,
                  const std::vector<ParamSpec>& values, const std::string& dir, bool readsFiles,
                  const std::vector<std::string>& skip = {}) {
  const ParamView view(decls, values);
  for (const auto& d : decls) {
    if (std::find(skip.begin(), skip.end(), d.name) != skip.end()) continue;
    k += d.name + "=" + formatValue(view.get(d.name)) + ";";
    // A file edited on disk must not be served from the cache.
    if (readsFiles && d.type == ParamType::Path && view.isSet(d.name)) {
      std::filesystem::path p(view.text(d.name));
      if (p.is_relative()) p = std::filesystem::path(dir) / p;
      std::error_code ec;
      const auto t = std::filesystem::last_write_time(p, ec);
      if (!ec) {
        k += '@';
        k += std::to_string(t.time_since_epoch().count());
        k += ';';
      }
    }
  }
}

bool reusesAcrossViews(const NodeDecl& d) {
  return std::any_of(d.outputs.begin(), d.outputs.end(),
                     [](const OutputDecl& o) { return o.reuse != ViewReuse::Reset; });
}

}  // namespace

void Executor::setGraph(Graph g, const CompileOptions& options) {
  Diagnostics diags;
  CompiledGraph c = compileGraph(g, reg_, diags, options);
  if (!diags.ok()) throw Error(diags.str().substr(0, diags.str().size() - 1));
  graph_ = std::move(g);
  compiled_ = std::move(c);
  // Drop state of nodes that are gone or changed type; keep the rest (and their cache).
  for (auto it = states_.begin(); it != states_.end();) {
    const NodeSpec* n = graph_.find(it->first);
    if (!n || n->type != it->second.type)
      it = states_.erase(it);
    else
      ++it;
  }
}

Executor::Keys Executor::nodeKey(const CompiledNode& cn, const RunSettings& s) const {
  const NodeSpec& spec = graph_.nodes[cn.node];
  std::string k = spec.type + "|";
  std::string sk = k;
  const bool files = cn.decl->category == NodeCategory::Resource;
  appendParams(k, cn.decl->params, spec.params, s.graphDir, files);
  appendParams(sk, cn.decl->params, spec.params, s.graphDir, files, cn.decl->viewParams);
  for (size_t i = 0; i < cn.inputs.size(); ++i) {
    const InputDecl& in = cn.decl->inputs[i];
    k += "|" + in.name + ":";
    sk += "|" + in.name + ":";
    for (const auto& l : cn.inputs[i]) {
      const std::string& src = graph_.nodes[l.source].id;
      const auto st = states_.find(src);
      const bool known = st != states_.end() && st->second.valid;
      std::string attrs;
      appendParams(attrs, in.linkParams, l.connection->attrs, s.graphDir, false);
      k += src + "." + std::to_string(l.sourceOutput) + "@" +
           std::to_string(st == states_.end() ? -1 : st->second.version) + "{" + attrs + "}";
      sk += src + "." + std::to_string(l.sourceOutput) + "@" +
            (known ? std::to_string(st->second.sceneKey) : "?") + "{" + attrs + "}";
    }
  }
  if (cn.decl->stochastic) {
    k += "|seed=" + std::to_string(s.seed);
    sk += "|seed=" + std::to_string(s.seed);
  }
  if (cn.decl->category == NodeCategory::Output) {
    const std::string out = "|out=" + s.outputDir + ",dir=" + s.graphDir + ",name=" + s.graphName;
    k += out;
    sk += out;
  }
  return {fnv1a(k), fnv1a(sk)};
}

RunReport Executor::run(const RunSettings& settings) {
  RunReport report;
  struct Pending {
    size_t index;
    std::unique_ptr<gl::TimerQuery> timer;
  };
  std::vector<Pending> timers;
  std::map<std::string, int64_t> samples;
  std::map<std::string, std::string> notes;
  const auto sliceEnd = settings.sliceMs > 0
                            ? std::chrono::steady_clock::now() +
                                  std::chrono::microseconds(int64_t(settings.sliceMs * 1000))
                            : std::chrono::steady_clock::time_point{};
  for (const auto& cn : compiled_.order) {
    const NodeSpec& spec = graph_.nodes[cn.node];
    NodeState& st = states_[spec.id];
    st.type = spec.type;
    NodeTiming timing{spec.id, spec.type, false, 0, 0};
    if (!settings.writeOutputs && cn.decl->category == NodeCategory::Output) continue;
    bool upstreamFailed = false;
    for (const auto& list : cn.inputs)
      for (const auto& l : list) {
        const std::string& src = graph_.nodes[l.source].id;
        if (report.failed.count(src) ||
            std::find(report.skipped.begin(), report.skipped.end(), src) != report.skipped.end())
          upstreamFailed = true;
      }
    if (upstreamFailed) {
      report.skipped.push_back(spec.id);
      continue;
    }
    const Keys keys = nodeKey(cn, settings);
    const uint64_t key = keys.key;
    if (settings.continueOnError && st.failedKey == key && !st.failure.empty()) {
      report.failed[spec.id] = st.failure;
      continue;
    }
    const bool sameKey = st.valid && st.key == key;
    const bool stochastic = cn.decl->stochastic;
    const int64_t target = settings.frameTarget;
    bool keep = sameKey;
    if (sameKey && stochastic)
      keep = target > 0
                 ? st.frames == target || (st.frames < target && st.lastFrame == settings.frame)
                 : st.lastFrame == settings.frame;
    if (!keep) {
      // Frame 0 begins a progressive sequence: it starts the estimate over, even where the
      // key is the same as last time's (a second render of the same graph in one executor).
      const bool accumulate =
          stochastic && sameKey && settings.frame != 0 && (target == 0 || st.frames < target);
      // Only the view moved upstream: a pass whose outputs may carry their history keeps it.
      const bool moved = stochastic && !sameKey && settings.reuseAcrossViews && st.valid &&
                         st.sceneKey == keys.scene && reusesAcrossViews(*cn.decl);
      std::map<std::string, std::vector<LinkInput>> inputs;
      for (size_t i = 0; i < cn.inputs.size(); ++i) {
        const InputDecl& in = cn.decl->inputs[i];
        auto& list = inputs[in.name];
        for (const auto& l : cn.inputs[i]) {
          const NodeSpec& src = graph_.nodes[l.source];
          const NodeDecl* sdecl = reg_.find(src.type);
          const std::string& port = sdecl->outputs[l.sourceOutput].name;
          const auto& outs = states_[src.id].outputs;
          const auto o = outs.find(port);
          list.push_back({o == outs.end() ? nullptr : o->second, l.type, src.id, port,
                          ParamView(in.linkParams, l.connection->attrs)});
        }
      }
      if (!st.impl) st.impl = cn.decl->create();
      ExecContext ctx(spec, *cn.decl, gpu_, settings, std::move(inputs), samples);
      ctx.setAccumulatedFrames(accumulate || moved ? st.frames : 0);
      ctx.setViewMoved(moved);
      ctx.setFrameKey(key ^ (uint64_t(ctx.accumulatedFrames()) * 0x9E3779B97F4A7C15ULL) ^
                      (moved ? 0x5bd1e995ULL : 0));
      ctx.setSliceEnd(sliceEnd);
      ctx.setUpstreamNotes(&notes);
      auto timer = std::make_unique<gl::TimerQuery>();
      const auto t0 = std::chrono::steady_clock::now();
      // Release the previous result first: nothing downstream keeps it, and a node that kept
      // its textures then gets them back from GpuServices::image instead of new ones each run.
      // Interactive runs keep what the node published last, for the viewport while a frame of
      // it is suspended (the node may then make new textures instead of reusing its own).
      const bool wasValid = st.valid;
      decltype(st.outputs) previous;
      if (settings.sliceMs > 0) previous = std::move(st.outputs);
      st.valid = false;
      st.outputs.clear();
      timer->begin();
      try {
        st.impl->execute(ctx);
      } catch (const Suspended& s) {
        // Part of a frame is done; what the node published before stays what downstream and
        // the viewport see until the frame is finished.
        timer->end();
        st.valid = wasValid;
        st.outputs = std::move(previous);
        report.suspended = spec.id;
        report.suspendedFraction = s.total > 0 ? double(s.done) / double(s.total) : 0;
        report.nodes.push_back(timing);
        break;  // the slice is used up: the nodes after this one wait for the next run
      } catch (const Cancelled&) {
        timer->end();
        throw;  // the observer stopped the run: not a failure of the node, and never kept
      } catch (const std::exception& e) {
        timer->end();
        if (!settings.continueOnError) throw;
        // A half-run node may have left GL state behind; nothing of it is kept.
        st.impl.reset();
        st.failedKey = key;
        st.failure = e.what();
        report.failed[spec.id] = e.what();
        continue;
      }
      timer->end();
      timing.cpuMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      timing.executed = true;
      st.failure.clear();
      st.outputs = ctx.outputs();
      st.samples = ctx.samples();
      st.notes = ctx.notes();
      for (const auto& w : ctx.warnings()) report.warnings.push_back(w);
      st.key = key;
      st.sceneKey = keys.scene;
      st.valid = true;
      st.lastFrame = settings.frame;
      st.frames = accumulate || moved ? st.frames + 1 : 1;
      ++st.version;
      ++st.executions;
      ++report.executed;
      for (const auto& f : ctx.files()) report.files.push_back(f);
      timers.push_back({report.nodes.size(), std::move(timer)});
    }
    for (const auto& [k, v] : st.samples) samples[k] = v;
    for (const auto& [k, v] : st.notes) notes[k] = v;
    report.nodes.push_back(timing);
  }
  for (auto& p : timers) report.nodes[p.index].gpuMs = p.timer->milliseconds();
  report.samples = samples;
  report.notes = notes;
  return report;
}

int Executor::executions(const std::string& id) const {
  const auto it = states_.find(id);
  return it == states_.end() ? 0 : it->second.executions;
}

int64_t Executor::frames(const std::string& id) const {
  const auto it = states_.find(id);
  return it == states_.end() ? 0 : it->second.frames;
}

std::shared_ptr<const Resource> Executor::output(const std::string& id,
                                                 const std::string& port) const {
  const auto it = states_.find(id);
  if (it == states_.end()) return nullptr;
  const auto o = it->second.outputs.find(port);
  return o == it->second.outputs.end() ? nullptr : o->second;
}

}  // namespace strata
