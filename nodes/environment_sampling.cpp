#include "environment_sampling.h"

#include <algorithm>
#include <cmath>

namespace strata::nodes {

EnvironmentDistribution environmentDistribution(const std::vector<float>& rgba, int w, int h) {
  EnvironmentDistribution d;
  // A coarse grid is enough to find the sun; the radiance itself still comes from the map.
  d.cols = std::min(w, 256);
  d.rows = std::max(1, std::min(h, d.cols / 2));
  const double pi = 3.14159265358979323846;
  std::vector<double> weight(size_t(d.cols) * d.rows), lum(weight.size());
  double total = 0;
  for (int j = 0; j < d.rows; ++j) {
    const double t0 = pi * j / d.rows, t1 = pi * (j + 1) / d.rows;
    const double omega = (2 * pi / d.cols) * (std::cos(t0) - std::cos(t1));
    const int y0 = j * h / d.rows, y1 = std::max(y0 + 1, (j + 1) * h / d.rows);
    for (int i = 0; i < d.cols; ++i) {
      const int x0 = i * w / d.cols, x1 = std::max(x0 + 1, (i + 1) * w / d.cols);
      double sum = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const float* p = &rgba[(size_t(y) * w + x) * 4];
          sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        }
      const double l = sum / double((y1 - y0) * (x1 - x0));
      lum[size_t(j) * d.cols + i] = l;
      weight[size_t(j) * d.cols + i] = l * omega;
      total += l * omega;
    }
  }
  if (!(total > 0) || !std::isfinite(total)) {  // a black map: sample the sphere uniformly
    for (int j = 0; j < d.rows; ++j) {
      const double t0 = pi * j / d.rows, t1 = pi * (j + 1) / d.rows;
      for (int i = 0; i < d.cols; ++i) {
        lum[size_t(j) * d.cols + i] = 1;
        weight[size_t(j) * d.cols + i] = (2 * pi / d.cols) * (std::cos(t0) - std::cos(t1));
      }
    }
    total = 4 * pi;
  }
  d.density.resize(weight.size());
  for (size_t k = 0; k < weight.size(); ++k) d.density[k] = float(lum[k] / total);
  d.marginal.assign(d.rows + 1, 0.0f);
  d.conditional.assign(size_t(d.cols + 1) * d.rows, 0.0f);
  double acc = 0;
  for (int j = 0; j < d.rows; ++j) {
    double row = 0;
    for (int i = 0; i < d.cols; ++i) row += weight[size_t(j) * d.cols + i];
    double c = 0;
    for (int i = 0; i < d.cols; ++i) {
      d.conditional[size_t(j) * (d.cols + 1) + i] = row > 0 ? float(c / row) : float(i) / d.cols;
      c += weight[size_t(j) * d.cols + i];
    }
    d.conditional[size_t(j) * (d.cols + 1) + d.cols] = 1.0f;
    d.marginal[j] = float(acc / total);
    acc += row;
  }
  d.marginal[d.rows] = 1.0f;
  return d;
}

void buildEnvironmentSampling(EnvironmentResource& env, const std::vector<float>& rgba, int w,
                              int h, GpuServices& gpu) {
  const EnvironmentDistribution d = environmentDistribution(rgba, w, h);
  auto make = [&](int tw, int th, const std::vector<float>& data) {
    auto t = std::make_shared<gl::Texture>(gl::Texture::create2D(GL_R32F, tw, th));
    gpu.countTexture();
    t->setFilter(GL_NEAREST, GL_CLAMP_TO_EDGE);
    glTextureSubImage2D(t->id(), 0, 0, 0, tw, th, GL_RED, GL_FLOAT, data.data());
    return t;
  };
  env.sampleCols = d.cols;
  env.sampleRows = d.rows;
  env.sampleDensity = make(d.cols, d.rows, d.density);
  env.sampleMarginal = make(d.rows + 1, 1, d.marginal);
  env.sampleConditional = make(d.cols + 1, d.rows, d.conditional);
}

}  // namespace strata::nodes
