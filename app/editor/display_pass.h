#pragma once
// Turns whatever a port carries into an 8-bit texture the viewport can draw: colour layers
// with exposure, scalars as grey, depth as a ramp, normals as RGB, a hit bundle as its normals.
#include <memory>
#include <string>

#include "exec/gpu_services.h"
#include "exec/resources.h"

namespace strata::editor {

class DisplayPass {
 public:
  explicit DisplayPass(GpuServices& gpu) : gpu_(gpu) {}
  // False when the resource is not an image; `what` then describes it in words.
  bool update(const Resource& r, PortType type, float exposureStops, std::string& what);
  unsigned texture() const { return texture_ ? texture_->id() : 0; }
  int width() const { return texture_ ? texture_->width() : 0; }
  int height() const { return texture_ ? texture_->height() : 0; }

 private:
  GpuServices& gpu_;
  std::unique_ptr<gl::Texture> texture_;
};

}  // namespace strata::editor
