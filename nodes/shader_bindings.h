#pragma once
// Uniform plumbing shared by passes: each shaders/common/*.glsl has its binder here.
#include "exec/gpu_services.h"
#include "exec/resources.h"
#include "gl/shader_library.h"

namespace strata::nodes {

// Texture units reserved by the common includes; pass-specific inputs use units 1–7.
constexpr int kUnitVolume = 8;
constexpr int kUnitEnvironment = 9;
constexpr int kUnitRandom = 10;
constexpr int kUnitTransfer = 11;
constexpr int kUnitBricks = 12;
constexpr int kUnitEnvDensity = 13, kUnitEnvMarginal = 14, kUnitEnvConditional = 15;

void bindCamera(GLuint program, const CameraResource& cam);
void bindVolume(GLuint program, const VolumeResource& vol);
gl::Defines environmentDefines(const EnvironmentResource& env);
void bindEnvironment(GLuint program, const EnvironmentResource& env);
// common/environment_sampling.glsl's distribution (a map's; procedural skies need nothing).
void bindEnvironmentSampling(GLuint program, const EnvironmentResource& env);
// RANDOM_SIZE and RANDOM_MODE for common/sample_source.glsl; `random` is the node's `random`.
gl::Defines randomDefines(const std::string& random);
void bindRandom(GLuint program, GpuServices& gpu, uint32_t seed, int frame);
// FirstHit's G-buffer for passes that continue from the hit: uPosition (unit 1), uNormal
// (unit 2), uImageSize, and uIso (the surfaces' normalized isovalues, when the shader has it).
void bindHit(GLuint program, const HitResource& hit);
void bindImageTexture(int unit, const gl::Texture& t);  // sampler read, nearest
void bindStorage(int unit, const gl::Texture& t);       // image load/store

}  // namespace strata::nodes
