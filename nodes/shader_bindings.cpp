#include "shader_bindings.h"

#include <cmath>

#include "gl/shader_library.h"

namespace strata::nodes {

using gl::setUniform;

void bindCamera(GLuint p, const CameraResource& c) {
  glProgramUniform2i(p, glGetUniformLocation(p, "uImageSize"), c.width, c.height);
  setUniform(p, "uCamPos", c.position.x, c.position.y, c.position.z);
  setUniform(p, "uCamForward", c.forward.x, c.forward.y, c.forward.z);
  setUniform(p, "uCamRight", c.right.x, c.right.y, c.right.z);
  setUniform(p, "uCamUp", c.up.x, c.up.y, c.up.z);
  setUniform(p, "uTanHalfFov", static_cast<float>(std::tan(glm::radians(c.fovYDeg) * 0.5)));
  setUniform(p, "uPixelJitter", c.jitter.x, c.jitter.y);
}

void bindVolume(GLuint p, const VolumeResource& v) {
  glBindTextureUnit(kUnitVolume, v.texture->id());
  setUniform(p, "uVolume", kUnitVolume);
  setUniform(p, "uBoxMin", v.boxMin.x, v.boxMin.y, v.boxMin.z);
  setUniform(p, "uBoxMax", v.boxMax.x, v.boxMax.y, v.boxMax.z);
  glProgramUniform3i(p, glGetUniformLocation(p, "uDims"), v.dims.x, v.dims.y, v.dims.z);
}

gl::Defines environmentDefines(const EnvironmentResource& env) {
  return {{"ENV_KIND", std::to_string(static_cast<int>(env.kind))}};
}

void bindEnvironment(GLuint p, const EnvironmentResource& e) {
  setUniform(p, "uEnvIntensity", e.intensity);
  switch (e.kind) {
    case EnvironmentResource::Kind::Uniform:
      setUniform(p, "uEnvColor", e.color.x, e.color.y, e.color.z);
      break;
    case EnvironmentResource::Kind::Gradient:
      setUniform(p, "uEnvZenith", e.zenith.x, e.zenith.y, e.zenith.z);
      setUniform(p, "uEnvHorizon", e.horizon.x, e.horizon.y, e.horizon.z);
      setUniform(p, "uEnvGround", e.ground.x, e.ground.y, e.ground.z);
      break;
    case EnvironmentResource::Kind::Map:
      glBindTextureUnit(kUnitEnvironment, e.map->id());
      setUniform(p, "uEnvMap", kUnitEnvironment);
      setUniform(p, "uEnvRotation", static_cast<float>(glm::radians(e.rotationDeg)));
      break;
  }
}

void bindEnvironmentSampling(GLuint p, const EnvironmentResource& e) {
  if (e.kind != EnvironmentResource::Kind::Map) return;
  glBindTextureUnit(kUnitEnvDensity, e.sampleDensity->id());
  glBindTextureUnit(kUnitEnvMarginal, e.sampleMarginal->id());
  glBindTextureUnit(kUnitEnvConditional, e.sampleConditional->id());
  setUniform(p, "uEnvDensity", kUnitEnvDensity);
  setUniform(p, "uEnvMarginal", kUnitEnvMarginal);
  setUniform(p, "uEnvConditional", kUnitEnvConditional);
  glProgramUniform2i(p, glGetUniformLocation(p, "uEnvGrid"), e.sampleCols, e.sampleRows);
}

gl::Defines randomDefines(const std::string& random) {
  return {{"RANDOM_SIZE", std::to_string(GpuServices::kRandomSize)},
          {"RANDOM_MODE", random == "independent" ? "1"
                          : random == "r2"        ? "2"
                                                  : "0"}};
}

void bindRandom(GLuint p, GpuServices& gpu, uint32_t seed, int frame) {
  glBindTextureUnit(kUnitRandom, gpu.randomVectors(seed).id());
  setUniform(p, "uRandom", kUnitRandom);
  // Each frame reads the texture through fresh offsets: new samples, same texture.
  const GLuint mixed = seed * 0x9E3779B9u ^ static_cast<GLuint>(frame) * 0x85EBCA6Bu;
  glProgramUniform1ui(p, glGetUniformLocation(p, "uRandomSeed"), mixed);
  // The hashed and low-discrepancy sources take seed and frame apart (sample_source.glsl).
  glProgramUniform1ui(p, glGetUniformLocation(p, "uSampleSeed"), seed * 0x9E3779B9u);
  glProgramUniform1i(p, glGetUniformLocation(p, "uSampleFrame"), frame);
}

void bindHit(GLuint p, const HitResource& hit) {
  glProgramUniform2i(p, glGetUniformLocation(p, "uImageSize"), hit.camera->width,
                     hit.camera->height);
  gl::setUniformArray(p, "uIso", hit.isoNormalized);
  setUniform(p, "uPosition", 1);
  setUniform(p, "uNormal", 2);
  bindImageTexture(1, *hit.position);
  bindImageTexture(2, *hit.normal);
}

void bindImageTexture(int unit, const gl::Texture& t) {
  glBindTextureUnit(unit, t.id());
}

void bindStorage(int unit, const gl::Texture& t) {
  glBindImageTexture(unit, t.id(), 0, GL_FALSE, 0, GL_READ_WRITE, t.format());
}

}  // namespace strata::nodes
