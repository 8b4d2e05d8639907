// GraphEditor's commands on the shot: keys added, moved, removed and re-interpolated as undoable
// steps over graph/animation_edit.h, and which track keys a given value.
#include "graph/animation_edit.h"
#include "graph/graph_editor.h"

namespace strata {

namespace {

std::string keyStep(const std::string& target, int64_t frame) {
  return "key:" + target + "@" + std::to_string(frame);
}

}  // namespace

std::string GraphEditor::setKey(const std::string& target, int64_t frame,
                                const std::string& yamlValue) {
  Graph next = graph_;
  if (auto e = setAnimationKey(next, *reg_, target, frame, yamlValue); !e.empty()) return e;
  return commit(std::move(next), keyStep(target, frame));
}

std::string GraphEditor::removeKey(const std::string& target, int64_t frame) {
  Graph next = graph_;
  if (auto e = removeAnimationKey(next, *reg_, target, frame); !e.empty()) return e;
  return commit(std::move(next), "");
}

std::string GraphEditor::moveKey(const std::string& target, int64_t from, int64_t to) {
  Graph next = graph_;
  if (auto e = moveAnimationKey(next, *reg_, target, from, to); !e.empty()) return e;
  return commit(std::move(next), "");
}

std::string GraphEditor::setKeyInterpolation(const std::string& target, int64_t frame,
                                             const std::string& interp, const std::string& ease) {
  Graph next = graph_;
  if (auto e = setAnimationKeyInterp(next, *reg_, target, frame, interp, ease); !e.empty())
    return e;
  return commit(std::move(next), "");
}

std::string GraphEditor::setPoseKey(
    const std::string& camera, int64_t frame,
    const std::vector<std::pair<std::string, std::string>>& values) {
  Graph next = graph_;
  if (auto e = strata::setPoseKey(next, *reg_, camera, frame, values); !e.empty()) return e;
  return commit(std::move(next), keyStep(camera + ".pose", frame));
}

std::string GraphEditor::setShotFrames(int64_t first, int64_t last, double fps) {
  Graph next = graph_;
  if (auto e = strata::setShotFrames(next, *reg_, first, last, fps); !e.empty()) return e;
  return commit(std::move(next), "shot-frames");
}

std::string GraphEditor::trackFor(const Target& want) const {
  if (!graph_.animation) return "";
  for (const auto& t : graph_.animation->tracks) {
    Target got;
    if (resolveTarget(t.target, got).empty() && got == want) return t.target;
  }
  return "";
}

}  // namespace strata
