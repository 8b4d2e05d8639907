#include "editor/display_pass.h"

#include <glm/glm.hpp>

namespace strata::editor {

namespace {

std::string describe(const Resource& r) {
  if (auto v = dynamic_cast<const VolumeResource*>(&r))
    return "Volume " + std::to_string(v->dims.x) + "x" + std::to_string(v->dims.y) + "x" +
           std::to_string(v->dims.z) + ", data " + std::to_string(v->dataMin) + " .. " +
           std::to_string(v->dataMax);
  if (auto c = dynamic_cast<const CameraResource*>(&r))
    return "Camera " + std::to_string(c->width) + "x" + std::to_string(c->height);
  if (auto s = dynamic_cast<const SurfacesResource*>(&r))
    return std::to_string(s->count()) + " surface(s)";
  if (dynamic_cast<const EnvironmentResource*>(&r)) return "an environment";
  if (dynamic_cast<const TransferResource*>(&r)) return "a transfer function";
  return "not an image";
}

}  // namespace

bool DisplayPass::update(const Resource& r, PortType type, float exposureStops, std::string& what) {
  const gl::Texture* source = nullptr;
  int mode = 0;
  glm::vec2 depthRange(0, 1);
  if (auto img = dynamic_cast<const ImageResource*>(&r)) {
    source = img->texture.get();
    mode = type == PortType::Scalar   ? 1
           : type == PortType::Depth  ? 2
           : type == PortType::Normal ? 3
                                      : 0;
  } else if (auto hit = dynamic_cast<const HitResource*>(&r)) {
    source = hit->normal.get();
    mode = 3;
  }
  if (!source) {
    what = describe(r);
    return false;
  }
  // Camera-space depth of a unit box seen from the usual orbit distances.
  if (mode == 2) depthRange = {0.5f, 4.0f};
  const int w = source->width(), h = source->height();
  if (!texture_ || texture_->width() != w || texture_->height() != h) {
    texture_ = std::make_unique<gl::Texture>(gl::Texture::create2D(GL_RGBA8, w, h));
    texture_->setFilter(GL_LINEAR, GL_CLAMP_TO_EDGE);
  }
  auto program = gpu_.shaders().compute("display.comp", {}, "viewport");
  const GLuint p = program->id();
  glProgramUniform2i(p, glGetUniformLocation(p, "uImageSize"), w, h);
  glProgramUniform1i(p, glGetUniformLocation(p, "uMode"), mode);
  glProgramUniform1f(p, glGetUniformLocation(p, "uScale"), std::exp2(exposureStops));
  glProgramUniform2f(p, glGetUniformLocation(p, "uDepthRange"), depthRange.x, depthRange.y);
  glBindTextureUnit(1, source->id());
  glBindImageTexture(0, texture_->id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
  gpu_.dispatch2D(p, w, h);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  return true;
}

}  // namespace strata::editor
