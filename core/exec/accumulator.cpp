#include "exec/accumulator.h"

namespace strata {

std::shared_ptr<gl::Texture> Accumulator::add(GpuServices& gpu, const gl::Texture& frame,
                                              bool reset, const std::string& requester) {
  const int w = frame.width(), h = frame.height();
  if (!sum_ || sum_->width() != w || sum_->height() != h) {
    sum_ = std::make_unique<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, w, h));
    compensation_ = std::make_unique<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, w, h));
    gpu.countTexture();
    gpu.countTexture();
    reset = true;
  }
  frames_ = reset ? 1 : frames_ + 1;
  mean_ = gpu.image(w, h, std::move(mean_));
  auto program = gpu.shaders().compute("accumulate.comp", {}, requester);
  const GLuint p = program->id();
  glBindImageTexture(0, sum_->id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindImageTexture(1, compensation_->id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindImageTexture(2, mean_->id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glBindTextureUnit(1, frame.id());
  gl::setUniform(p, "uFrame", 1);
  glProgramUniform2i(p, glGetUniformLocation(p, "uImageSize"), w, h);
  gl::setUniform(p, "uReset", reset ? 1 : 0);
  gl::setUniform(p, "uInvCount", static_cast<float>(1.0 / static_cast<double>(frames_)));
  gpu.dispatch2D(p, w, h);
  return mean_;
}

}  // namespace strata
