#pragma once
// The shot's timeline: play and pause, the current frame (scrubbed on the ruler, stepped with
// the arrow keys), the shot's range and frame rate, and a row of keys per track — click to
// select, drag to move, right-click for the interpolation and ease or to delete, Delete while
// the mouse is over it. Every change is a GraphEditor command, so it undoes. The current frame
// is the editor's (EditorContext::frame); the app renders and inspects the graph as it sets it.
#include <cstdint>
#include <string>

#include "editor/editor_context.h"

namespace strata::editor {

class Timeline {
 public:
  void draw(EditorContext& ctx);
  // Advances a playing shot: one frame per UI frame at most, and no faster than its fps, so
  // every frame is shown (the viewport renders each at the preview divisor).
  void tick(EditorContext& ctx, double seconds);
  bool playing() const { return playing_; }
  void togglePlay(EditorContext& ctx);
  void step(EditorContext& ctx, int64_t by);   // wraps nothing: stops at the ends
  void jump(EditorContext& ctx, bool toLast);  // to the shot's first or last frame
  // Deletes the selected key when the mouse is over the timeline (and nothing when none is
  // selected); false when the mouse is elsewhere: the canvas's selection is what Delete
  // removes then.
  bool deleteSelectedKey(EditorContext& ctx);

 private:
  void controls(EditorContext& ctx);
  void ruler(EditorContext& ctx, float x0, float width);
  void trackRow(EditorContext& ctx, const std::string& track, float x0, float width);
  void keyMenu(EditorContext& ctx);
  float xOf(double frame, float x0, float width) const;
  int64_t frameAt(float x, float x0, float width) const;

  bool playing_ = false, hovered_ = false;
  double sincePlayed_ = 0;
  int64_t first_ = 1, last_ = 1;
  std::string selTrack_;  // the selected key: its track and frame
  int64_t selFrame_ = 0;
  std::string dragTrack_;
  int64_t dragFrom_ = 0, dragTo_ = 0;
  // The range fields while they are being typed in.
  int editFirst_ = 1, editLast_ = 48;
  double editFps_ = 24;
};

// The frame clamped to the shot (1 without one).
int64_t clampFrame(const Graph& g, int64_t frame);

}  // namespace strata::editor
