#include "exec/accumulator.h"

#include <cmath>

namespace strata {

namespace {

void bindImage(int unit, const gl::Texture& t) {
  glBindImageTexture(unit, t.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
}

}  // namespace

Accumulator::State Accumulator::make(GpuServices& gpu, int w, int h) const {
  State s;
  for (auto* t : {&s.sum, &s.compensation, &s.moments, &s.within}) {
    *t = std::make_unique<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, w, h));
    gpu.countTexture();
  }
  return s;
}

std::shared_ptr<gl::Texture> Accumulator::add(GpuServices& gpu, const gl::Texture& frame,
                                              bool reset, const std::string& requester) {
  History h;
  h.kind = reset ? History::Kind::Reset : History::Kind::Continue;
  return add(gpu, frame, nullptr, h, nullptr, requester).mean;
}

Estimate Accumulator::add(GpuServices& gpu, const gl::Texture& frame,
                          const gl::Texture* frameVariance, const History& history,
                          std::shared_ptr<const HitResource> hit, const std::string& requester) {
  const int w = frame.width(), h = frame.height();
  History::Kind kind = history.kind;
  if (!state_.fits(w, h)) {
    state_ = make(gpu, w, h);
    kind = History::Kind::Reset;
  }
  // Reprojection needs both views' G-buffers, of this size; anything else starts over.
  if (kind == History::Kind::Reproject &&
      (history.bound == 0 || !hit || !previousHit_ || !previousHit_->camera ||
       previousHit_->camera->width != w || previousHit_->camera->height != h ||
       hit->camera->width != w || hit->camera->height != h))
    kind = History::Kind::Reset;
  if (kind == History::Kind::Reproject) reproject(gpu, *hit, history.bound, requester);
  frames_ = kind == History::Kind::Reset ? 1 : frames_ + 1;
  if (hit) previousHit_ = std::move(hit);

  mean_ = gpu.image(w, h, std::move(mean_));
  variance_ = gpu.image(w, h, std::move(variance_));
  auto program = gpu.shaders().compute("accumulate.comp", {}, requester);
  const GLuint p = program->id();
  bindImage(0, *state_.sum);
  bindImage(1, *state_.compensation);
  bindImage(2, *state_.moments);
  bindImage(3, *state_.within);
  bindImage(4, *mean_);
  bindImage(5, *variance_);
  glBindTextureUnit(1, frame.id());
  glBindTextureUnit(2, frameVariance ? frameVariance->id() : frame.id());
  gl::setUniform(p, "uFrame", 1);
  gl::setUniform(p, "uFrameVariance", 2);
  gl::setUniform(p, "uHasFrameVariance", frameVariance ? 1 : 0);
  glProgramUniform2i(p, glGetUniformLocation(p, "uImageSize"), w, h);
  gl::setUniform(p, "uReset", kind == History::Kind::Reset ? 1 : 0);
  gpu.dispatch2D(p, w, h);
  return {mean_, variance_};
}

void Accumulator::reproject(GpuServices& gpu, const HitResource& hit, int bound,
                            const std::string& requester) {
  const int w = hit.camera->width, h = hit.camera->height;
  if (!spare_.fits(w, h)) spare_ = make(gpu, w, h);
  const HitResource& prev = *previousHit_;
  const CameraResource& c = *prev.camera;
  auto program = gpu.shaders().compute("accumulate_reproject.comp", {}, requester);
  const GLuint p = program->id();
  const gl::Texture* in[] = {state_.sum.get(),    state_.compensation.get(), state_.moments.get(),
                             state_.within.get(), prev.position.get(),       prev.normal.get(),
                             hit.position.get(),  hit.normal.get()};
  const char* names[] = {"uPrevSum",      "uPrevCompensation", "uPrevMoments", "uPrevWithin",
                         "uPrevPosition", "uPrevNormal",       "uPosition",    "uNormal"};
  for (int i = 0; i < 8; ++i) {
    glBindTextureUnit(i + 1, in[i]->id());
    gl::setUniform(p, names[i], i + 1);
  }
  bindImage(0, *spare_.sum);
  bindImage(1, *spare_.compensation);
  bindImage(2, *spare_.moments);
  bindImage(3, *spare_.within);
  glProgramUniform2i(p, glGetUniformLocation(p, "uImageSize"), w, h);
  glProgramUniform2i(p, glGetUniformLocation(p, "uPrevImageSize"), c.width, c.height);
  gl::setUniform(p, "uPrevCamPos", c.position.x, c.position.y, c.position.z);
  gl::setUniform(p, "uPrevCamForward", c.forward.x, c.forward.y, c.forward.z);
  gl::setUniform(p, "uPrevCamRight", c.right.x, c.right.y, c.right.z);
  gl::setUniform(p, "uPrevCamUp", c.up.x, c.up.y, c.up.z);
  gl::setUniform(p, "uPrevTanHalfFov",
                 static_cast<float>(std::tan(c.fovYDeg * 3.14159265358979 / 360.0)));
  gl::setUniform(p, "uPrevJitter", c.jitter.x, c.jitter.y);
  gl::setUniform(p, "uBound", static_cast<float>(bound));
  gpu.dispatch2D(p, w, h);
  std::swap(state_, spare_);
}

}  // namespace strata
