#include "spherical_harmonics.h"

#include <cmath>

#include "shader_bindings.h"

namespace strata::nodes::sh {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::array<double, kCoeffs> basis(const glm::dvec3& d) {
  return {0.282094791773878,
          0.488602511902920 * d.y,
          0.488602511902920 * d.z,
          0.488602511902920 * d.x,
          1.092548430592079 * d.x * d.y,
          1.092548430592079 * d.y * d.z,
          0.315391565252520 * (3 * d.z * d.z - 1),
          1.092548430592079 * d.x * d.z,
          0.546274215296040 * (d.x * d.x - d.y * d.y)};
}

glm::dvec3 cosineBands() {
  return {kPi, 2 * kPi / 3, kPi / 4};
}

glm::dvec3 phongBands(double q) {
  return {1.0, (q + 1) / (q + 2), q / (q + 3)};
}

glm::dvec3 convolve(const Coeffs& c, const glm::dvec3& axis, const glm::dvec3& bands) {
  const auto y = basis(axis);
  glm::dvec3 r = bands.x * c[0] * y[0];
  for (int k = 1; k < 4; ++k) r += bands.y * c[k] * y[k];
  for (int k = 4; k < kCoeffs; ++k) r += bands.z * c[k] * y[k];
  return r;
}

glm::dvec3 latLongDirection(int i, int j, int w, int h) {
  const double theta = kPi * (j + 0.5) / h, phi = 2 * kPi * (i + 0.5) / w;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

double latLongSolidAngle(int j, int w, int h) {
  return (2 * kPi / w) * (std::cos(kPi * j / h) - std::cos(kPi * (j + 1) / h));
}

Coeffs projectLatLong(const std::vector<float>& rgba, int w, int h) {
  Coeffs c{};
  for (int j = 0; j < h; ++j) {
    const double omega = latLongSolidAngle(j, w, h);
    for (int i = 0; i < w; ++i) {
      const float* p = &rgba[(size_t(j) * w + i) * 4];
      const glm::dvec3 L(p[0], p[1], p[2]);
      const auto y = basis(latLongDirection(i, j, w, h));
      for (int k = 0; k < kCoeffs; ++k) c[k] += L * (y[k] * omega);
    }
  }
  return c;
}

Coeffs projectEnvironment(const EnvironmentResource& env, GpuServices& gpu) {
  const bool map = env.kind == EnvironmentResource::Kind::Map;
  const int w = map ? env.map->width() : 256, h = map ? env.map->height() : 128;
  auto program = gpu.shaders().compute("environment_latlong.comp", environmentDefines(env),
                                       "environment harmonics");
  const GLuint prog = program->id();
  bindEnvironment(prog, env);
  glProgramUniform2i(prog, glGetUniformLocation(prog, "uImageSize"), w, h);
  const gl::Texture grid = gl::Texture::create2D(GL_RGBA32F, w, h);
  bindStorage(0, grid);
  gpu.dispatch2D(prog, w, h);
  return projectLatLong(grid.readRgba(), w, h);
}

const Coeffs& EnvironmentHarmonics::get(const std::shared_ptr<const EnvironmentResource>& env,
                                        GpuServices& gpu) {
  if (env_.lock() != env) {
    coeffs_ = projectEnvironment(*env, gpu);
    env_ = env;
  }
  return coeffs_;
}

}  // namespace strata::nodes::sh
