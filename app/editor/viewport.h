#pragma once
// Shows any port of the viewed node, with exposure and a preview resolution. Dragging the
// image orbits the camera that feeds it and the wheel moves it closer: both are ordinary
// parameter edits, so they undo like any other. The cuts' outlines and handles lie on top
// (editor/cut_overlay.h). The "denoised" toggle shows stochastic layers
// through a Denoise while they refine (LiveRender::denoise): a view setting, never saved.
#include <memory>
#include <string>

#include "editor/cut_overlay.h"
#include "editor/display_pass.h"
#include "editor/editor_context.h"

namespace strata::editor {

class Viewport {
 public:
  explicit Viewport(GpuServices& gpu) : display_(gpu) {}
  // Before the GL frame: converts the viewed port for display.
  void refresh(EditorContext& ctx);
  void draw(EditorContext& ctx);
  int divisor = 1;  // preview resolution: camera size / divisor
  float exposure = 0;

 private:
  std::string cameraFor(EditorContext& ctx, const std::string& node) const;
  // The node and port the viewport shows: an Output shows what feeds its image.
  bool resolveView(EditorContext& ctx, std::string& node, std::string& port, PortType& type) const;

  DisplayPass display_;
  CutOverlay cuts_;
  // What the display texture shows now, so an unchanged view costs no pass per UI frame. Weak:
  // holding the result would keep the executor from reusing its textures.
  std::weak_ptr<const Resource> shown_;
  PortType shownType_{};
  float shownExposure_ = 0;
  bool hasImage_ = false;
  std::string description_;
  bool orbiting_ = false;
};

}  // namespace strata::editor
