#include "exec/node_impl.h"

#include <algorithm>
#include <filesystem>

namespace strata {

const std::vector<LinkInput>& ExecContext::inputs(const std::string& name) const {
  static const std::vector<LinkInput> none;
  const auto it = inputs_.find(name);
  return it == inputs_.end() ? none : it->second;
}

void ExecContext::setOutput(const std::string& name, std::shared_ptr<const Resource> value) {
  if (!decl_.output(name)) fail("internal: publishes undeclared output '" + name + "'");
  outputs_[name] = std::move(value);
}

History ExecContext::history(const std::string& output) const {
  History h;
  if (accumulated_ == 0) return h;
  h.kind = History::Kind::Continue;
  const bool newShotFrame = run_.shotHistory > 0 && run_.shotFrameStart;
  if (!viewMoved_ && !newShotFrame) return h;
  const OutputDecl* o = decl_.output(output);
  const ViewReuse reuse = o ? o->reuse : ViewReuse::Reset;
  if (reuse == ViewReuse::Reset) {
    h.kind = History::Kind::Reset;
  } else {
    h.kind = History::Kind::Reproject;
    if (reuse == ViewReuse::Bounded) {
      h.bound = decl_.historyParam.empty() ? 0 : int(params_.integer(decl_.historyParam));
      if (h.bound <= 0) h.kind = History::Kind::Reset;
    }
    // Along a shot every carried estimate keeps a bounded past, the view-dependent ones the
    // smaller of their own bound and the shot's.
    if (h.kind == History::Kind::Reproject && run_.shotHistory > 0)
      h.bound = h.bound < 0 ? run_.shotHistory : std::min(h.bound, run_.shotHistory);
  }
  return h;
}

std::string ExecContext::resolveInputPath(const std::string& p) const {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(run_.graphDir) / path).lexically_normal().string();
}

std::string ExecContext::resolveOutputPath(const std::string& p) const {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  const std::string base = run_.outputDir.empty() ? run_.graphDir : run_.outputDir;
  return (std::filesystem::path(base) / path).lexically_normal().string();
}

void ExecContext::fail(const std::string& message) const {
  Diagnostic d{spec_.loc, spec_.id, message};
  throw Error(d.format());
}

}  // namespace strata
