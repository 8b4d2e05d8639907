#include "reference/cpu_reference.h"

#include <algorithm>
#include <cmath>

#include "paper_lobe.h"
#include "sampling/paper_sampling.h"

namespace strata::reference {

using sampling::focusDirection;
using sampling::foldToHemisphere;
using sampling::lobeWeight;
using sampling::uniformSphere;

SphereVolume::SphereVolume(int dims) : dims_(dims), v_(size_t(dims) * dims * dims) {
  size_t i = 0;
  double maxv = 0;
  for (int z = 0; z < dims; ++z)
    for (int y = 0; y < dims; ++y)
      for (int x = 0; x < dims; ++x) {
        const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / double(dims) * 2.0 - 1.0;
        // The Volume node computes in double and stores float before windowing.
        v_[i] = float(std::max(0.0, 1.0 - glm::length(p)));
        maxv = std::max(maxv, v_[i]);
        ++i;
      }
  dataMax_ = maxv;
  for (auto& x : v_) x = std::lround(std::clamp(x / maxv, 0.0, 1.0) * 65535.0) / 65535.0;
}

double SphereVolume::texel(int x, int y, int z) const {
  x = std::clamp(x, 0, dims_ - 1);
  y = std::clamp(y, 0, dims_ - 1);
  z = std::clamp(z, 0, dims_ - 1);
  return v_[(size_t(z) * dims_ + y) * dims_ + x];
}

double SphereVolume::sample(const glm::dvec3& w) const {
  const glm::dvec3 u = (w + 0.5) * double(dims_) - 0.5;  // box [−0.5, 0.5]³ → texel space
  const glm::dvec3 f = glm::floor(u);
  const glm::dvec3 t = u - f;
  const int x = int(f.x), y = int(f.y), z = int(f.z);
  double c = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    c += texel(x + dx, y + dy, z + dz) * (dx ? t.x : 1 - t.x) * (dy ? t.y : 1 - t.y) *
         (dz ? t.z : 1 - t.z);
  }
  return c;
}

glm::dvec3 SphereVolume::gradient(const glm::dvec3& p) const {
  const double h = voxel();
  return {(sample(p + glm::dvec3(h, 0, 0)) - sample(p - glm::dvec3(h, 0, 0))) / (2 * h),
          (sample(p + glm::dvec3(0, h, 0)) - sample(p - glm::dvec3(0, h, 0))) / (2 * h),
          (sample(p + glm::dvec3(0, 0, h)) - sample(p - glm::dvec3(0, 0, h))) / (2 * h)};
}

bool SphereVolume::exitDistance(const glm::dvec3& o, const glm::dvec3& d, double& tFar) const {
  double tn = -1e300, tf = 1e300;
  for (int i = 0; i < 3; ++i) {
    const double inv = 1.0 / d[i];
    double t0 = (-0.5 - o[i]) * inv, t1 = (0.5 - o[i]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    tn = std::max(tn, t0);
    tf = std::min(tf, t1);
  }
  tFar = tf;
  return tf > std::max(tn, 0.0);
}

glm::dvec3 Gradient::operator()(const glm::dvec3& d) const {
  const double t = std::clamp(d.z, -1.0, 1.0);
  return t >= 0 ? glm::mix(horizon, zenith, std::sqrt(t))
                : glm::mix(horizon, ground, std::sqrt(-t));
}

static glm::dvec3 sphereSample(sampling::Pcg32& rng) {
  return uniformSphere(rng.uniform(), rng.uniform());
}

glm::dvec3 diffuseEstimate(const glm::dvec3& n, int samples, const Gradient& env, const Material& m,
                           sampling::Pcg32& rng) {
  glm::dvec3 sum(0);
  for (int i = 0; i < samples; ++i) {
    const glm::dvec3 d = foldToHemisphere(sphereSample(rng), n);
    sum += env(d) * std::max(glm::dot(n, d), 0.0);
  }
  return m.kd * 2.0 / samples * sum;
}

glm::dvec3 specularEstimate(const glm::dvec3& n, const glm::dvec3& v, int samples,
                            const Gradient& env, const Material& m, sampling::Pcg32& rng) {
  const glm::dvec3 r = 2.0 * n * glm::dot(n, v) - v;
  glm::dvec3 acc(0);
  double wsum = 0;
  for (int i = 0; i < samples; ++i) {
    const glm::dvec3 w = focusDirection(foldToHemisphere(sphereSample(rng), r), r, m.alphaSpec);
    const double lobe = lobeWeight(glm::dot(r, w), m.shininess);
    if (glm::dot(n, w) > 0) acc += env(w) * lobe;
    wsum += lobe;
  }
  return wsum > 0 ? m.ks * acc / wsum : glm::dvec3(0);
}

namespace {

double depthToExit(const ScatterScene& s, const glm::dvec3& o, const glm::dvec3& d) {
  double tf;
  if (!s.volume->exitDistance(o, d, tf)) return 0;
  // Constant extinction: the trapezoid rule the shader uses is exact, so this is σ·length,
  // stopped where the shader stops (the first step past optical depth 30).
  return std::min(s.sigma * tf, 30.0 + s.sigma * s.step);
}

// On the shader's grid of steps t_i = i · step from the start (common/scatter_march.glsl).
bool marchToSurface(const ScatterScene& s, const glm::dvec3& o, const glm::dvec3& d, double& tHit,
                    double& tau) {
  double tf;
  tau = 0;
  if (!s.volume->exitDistance(o, d, tf)) return false;
  const int steps = int(std::ceil(tf / s.step));
  double prev = s.volume->sample(o), prevT = 0;
  for (int i = 1; i <= steps; ++i) {
    const double tc = std::min(i * s.step, tf);
    const double v = s.volume->sample(o + d * tc);
    const double fa = prev - s.isoTo, fb = v - s.isoTo;
    if (fa != fb && fa * fb <= 0) {
      double a = prevT, b = tc, fA = fa, fB = fb;
      for (int j = 0; j < s.refine; ++j) {
        const double m = 0.5 * (a + b), fm = s.volume->sample(o + d * m) - s.isoTo;
        if ((fm < 0) == (fA < 0)) {
          a = m;
          fA = fm;
        } else {
          b = m;
          fB = fm;
        }
      }
      const double den = fA - fB;
      tHit = std::abs(den) > 1e-30 ? a + (b - a) * std::clamp(fA / den, 0.0, 1.0) : 0.5 * (a + b);
      tau += s.sigma * (tHit - prevT);
      return true;
    }
    tau += s.sigma * (tc - prevT);
    if (tau > 30) return false;
    prev = v;
    prevT = tc;
  }
  return false;
}

constexpr double kPi = 3.14159265358979323846;

// An orthonormal frame about unit a; any frame will do, the distributions are symmetric.
glm::dvec3 around(const glm::dvec3& a, double cosTheta, double phi) {
  const glm::dvec3 t = glm::normalize(std::abs(a.x) < 0.9 ? glm::cross(a, glm::dvec3(1, 0, 0))
                                                          : glm::cross(a, glm::dvec3(0, 1, 0)));
  const glm::dvec3 b = glm::cross(a, t);
  const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
  return sinTheta * (std::cos(phi) * t + std::sin(phi) * b) + cosTheta * a;
}

// (k_d/π) ∫ L T cos over the hemisphere of n2, without k_d, by the scene's estimator.
glm::dvec3 wayOut(const ScatterScene& s, const glm::dvec3& p2, const glm::dvec3& n2, int m,
                  sampling::Pcg32& rng) {
  auto radiance = [&](const glm::dvec3& d) { return s.env(d) * std::exp(-depthToExit(s, p2, d)); };
  glm::dvec3 out(0);
  if (s.wayOut == WayOut::Paper) {
    for (int j = 0; j < m; ++j) {
      const glm::dvec3 d2 = foldToHemisphere(sphereSample(rng), n2);
      out += radiance(d2) * std::max(glm::dot(n2, d2), 0.0);
    }
    return out * (2.0 / m);
  }
  if (s.wayOut == WayOut::Cosine) {
    for (int j = 0; j < m; ++j)
      out += radiance(around(n2, std::sqrt(1 - rng.uniform()), 2 * kPi * rng.uniform()));
    return out / double(m);
  }
  // MIS: ⌈m/2⌉ cosine and ⌊m/2⌋ sphere samples; one sample takes either with probability ½.
  const double nb = m == 1 ? 0.5 : (m + 1) / 2, ne = m == 1 ? 0.5 : m / 2;
  const double pe = 1 / (4 * kPi);
  for (int j = 0; j < m; ++j) {
    const bool cosine = m == 1 ? rng.uniform() < 0.5 : j < (m + 1) / 2;
    const glm::dvec3 d2 = cosine ? around(n2, std::sqrt(1 - rng.uniform()), 2 * kPi * rng.uniform())
                                 : sphereSample(rng);
    const double c = glm::dot(n2, d2);
    if (c <= 0) continue;
    const double pb = c / kPi;
    out += radiance(d2) * (pb / (nb * pb + ne * pe));
  }
  return out;
}

}  // namespace

glm::dvec3 scatterEstimate(const ScatterScene& s, const glm::dvec3& p1, const glm::dvec3& n1,
                           const glm::dvec3& v, int primary, int secondary, sampling::Pcg32& rng) {
  const glm::dvec3 axis = -v;
  const bool paper = !s.phongLobe;
  const double q = s.first.q, alpha = s.first.alphaT;
  // MIS of the rays that miss `to` (WayOut::Mis): the lobe g and its technique's density p.
  const bool mis = s.wayOut == WayOut::Mis;
  const int missSamples = std::max(1, primary / 2);
  const double nl = primary, ne = missSamples, pe = 1 / (4 * kPi);
  const double z = s.lobeNorm;
  auto densities = [&](const glm::dvec3& d, double& g, double& p) {
    const double c = glm::dot(axis, d);
    if (paper) {
      p = nodes::focusDensity(c, alpha);
      g = lobeWeight(c, q) * p / z;
    } else {
      p = g = c > 0 ? (q + 1) / (2 * kPi) * lobeWeight(c, q) : 0;
    }
  };
  glm::dvec3 sum(0), sumMiss(0);
  double wsum = 0;
  for (int i = 0; i < primary; ++i) {
    glm::dvec3 d1;
    double w = 1;
    if (paper) {
      d1 = focusDirection(foldToHemisphere(sphereSample(rng), axis), axis, alpha);
      w = lobeWeight(glm::dot(axis, d1), q);
    } else {  // the normalized Phong lobe: cos θ = u^(1/(q+1))
      d1 = around(axis, std::pow(1 - rng.uniform(), 1 / (q + 1)), 2 * kPi * rng.uniform());
    }
    wsum += w;
    if (glm::dot(d1, n1) >= 0 || w == 0) continue;
    double t2, tau1;
    glm::dvec3 L(0);
    if (!marchToSurface(s, p1, d1, t2, tau1)) {
      if (mis) {
        double g, p;
        densities(d1, g, p);
        sumMiss += s.env(d1) * std::exp(-tau1) * (g / (nl * p + ne * pe));
      } else {
        L = s.env(d1) * std::exp(-tau1);
      }
    } else {
      const glm::dvec3 p2 = p1 + d1 * t2;
      const glm::dvec3 g = s.volume->gradient(p2);
      glm::dvec3 n2 = glm::dot(g, g) > 0 ? glm::normalize(g) : -d1;
      if (glm::dot(n2, d1) > 0) n2 = -n2;
      L = s.second.kd * wayOut(s, p2, n2, secondary, rng) * std::exp(-tau1);
    }
    sum += w * L;
  }
  if (mis)
    for (int j = 0; j < missSamples; ++j) {
      const glm::dvec3 d = sphereSample(rng);  // the gradient sky's sampler: uniform
      double g, p;
      densities(d, g, p);
      if (g <= 0 || glm::dot(d, n1) >= 0) continue;
      double t2, tau;
      if (marchToSurface(s, p1, d, t2, tau)) continue;
      sumMiss += s.env(d) * std::exp(-tau) * (g / (nl * p + ne * pe));
    }
  return s.first.kt * ((wsum > 0 ? sum / wsum : glm::dvec3(0)) + sumMiss);
}

}  // namespace strata::reference
