// FirstHit on an analytic sphere against the closed-form ray–sphere intersection.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "exec/executor.h"
#include "nodes.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

struct Measured {
  double maxRadialErr = 0, maxPosErr = 0, rmsPosErr = 0, maxNormalDeg = 0, meanNormalDeg = 0,
         maxDepthErr = 0;
  int hits = 0, maskMismatches = 0, grazing = 0;
  double step = 0;
};

Measured measure(double iso, double stepVoxels, int refine, int size,
                 glm::dvec2 jitter = {0.5, 0.5}) {
  test::TempDir dir;
  const std::string yaml =
      "strata: 1\nname: fh\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
      "  cam: {type: Camera, width: " +
      std::to_string(size) + ", height: " + std::to_string(size) +
      ", azimuth: 37, elevation: 23, distance: 1.3, target: [0.01, -0.02, 0.015], jitter: [" +
      std::to_string(jitter.x) + ", " + std::to_string(jitter.y) +
      "]}\n"
      "  surf: {type: Surfaces, iso: [" +
      std::to_string(iso) +
      "]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf, step: " +
      std::to_string(stepVoxels) + ", refine: " + std::to_string(refine) +
      "}\n"
      "  out: {type: Output, image: hit.mask, path: o.exr}\n";
  // `image` must be Color: route the mask through a composite.
  std::string y = yaml;
  y.replace(y.find("image: hit.mask"), 15, "image: comp");
  y.insert(y.find("  out:"), "  comp: {type: Composite, layers: [hit.mask]}\n");
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(y, dir.path().string()));
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  auto hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
  const test::Pixels pos = test::readTexture(*hit->position);
  const test::Pixels nrm = test::readTexture(*hit->normal);
  const test::Pixels dep = test::readTexture(*hit->depth);
  const CameraResource& c = *hit->camera;
  const double R = (1.0 - iso) / 2;  // world radius
  Measured m;
  m.step = stepVoxels * hit->volume->minVoxelWorld();
  double sumPos2 = 0, sumDeg = 0;
  const double tanHalf = std::tan(glm::radians(double(c.fovYDeg)) / 2);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      // The shader's primary ray, in double precision.
      const double sx = (2.0 * (x + jitter.x) / size - 1.0) * tanHalf;
      const double sy = (1.0 - 2.0 * (y + jitter.y) / size) * tanHalf;
      const glm::dvec3 o(c.position);
      const glm::dvec3 d =
          glm::normalize(glm::dvec3(c.forward) + sx * glm::dvec3(c.right) + sy * glm::dvec3(c.up));
      const double b = -glm::dot(o, d);
      const double disc = b * b - (glm::dot(o, o) - R * R);
      const bool analyticHit = disc > 0;
      const bool measuredHit = pos.at(x, y)[3] >= 0;
      if (analyticHit != measuredHit) {
        // Only rays passing within a quarter voxel of the silhouette may disagree.
        if (std::fabs(disc) / (2 * R) < 0.25 / 64)
          ++m.grazing;
        else
          ++m.maskMismatches;
        continue;
      }
      if (!analyticHit) continue;
      const double t = b - std::sqrt(disc);
      const glm::dvec3 p = o + t * d;
      const glm::dvec3 q(pos.at(x, y)[0], pos.at(x, y)[1], pos.at(x, y)[2]);
      const double e = glm::length(p - q);
      const glm::dvec3 n =
          glm::normalize(glm::dvec3(nrm.at(x, y)[0], nrm.at(x, y)[1], nrm.at(x, y)[2]));
      const double deg = glm::degrees(std::acos(std::min(1.0, glm::dot(n, glm::normalize(p)))));
      const double z = t * glm::dot(d, glm::dvec3(c.forward));
      // Grazing hits have ill-conditioned positions; judge the well-posed ones.
      if (-glm::dot(d, glm::normalize(p)) < 0.2) continue;
      ++m.hits;
      m.maxPosErr = std::max(m.maxPosErr, e);
      m.maxRadialErr = std::max(m.maxRadialErr, std::fabs(glm::length(q) - R));
      sumPos2 += e * e;
      m.maxNormalDeg = std::max(m.maxNormalDeg, deg);
      sumDeg += deg;
      m.maxDepthErr = std::max(m.maxDepthErr, std::fabs(z - dep.at(x, y)[0]));
    }
  m.rmsPosErr = std::sqrt(sumPos2 / std::max(1, m.hits));
  m.meanNormalDeg = sumDeg / std::max(1, m.hits);
  return m;
}

}  // namespace

TEST(FirstHit, SphereHitsMatchTheClosedForm) {
  const Measured m = measure(0.5, 0.5, 8, 96);
  std::cout << "FirstHit sphere: step " << m.step << ", max radial error " << m.maxRadialErr << " ("
            << m.maxRadialErr / m.step << " steps), max position error " << m.maxPosErr << " (rms "
            << m.rmsPosErr << ") = " << m.maxPosErr / m.step << " steps; normal max "
            << m.maxNormalDeg << " deg, mean " << m.meanNormalDeg << " deg; depth max error "
            << m.maxDepthErr << "; " << m.hits << " hits, " << m.grazing << " grazing\n";
  ASSERT_GT(m.hits, 1500);
  EXPECT_EQ(m.maskMismatches, 0);
  // What remains is the trilinear reconstruction of the field (|x| is not trilinear), not the
  // marcher: it is the same at any step once refined; along the ray it grows as 1/cos.
  EXPECT_LT(m.maxRadialErr, 0.05 * m.step);
  EXPECT_LT(m.rmsPosErr, 0.05 * m.step);
  EXPECT_LT(m.maxPosErr, 0.2 * m.step);
  EXPECT_LT(m.maxDepthErr, 0.2 * m.step);
  EXPECT_LT(m.maxNormalDeg, 1.0);
  EXPECT_LT(m.meanNormalDeg, 0.25);
}

TEST(FirstHit, RefinementIsWhatMakesItAccurate) {
  // Without refinement the crossing is only known to within a step (secant only).
  const Measured coarse = measure(0.5, 4.0, 0, 48);
  const Measured fine = measure(0.5, 4.0, 12, 48);
  EXPECT_LT(fine.maxRadialErr, coarse.maxRadialErr / 4);
  EXPECT_LT(fine.maxRadialErr, 0.02 * fine.step);
}

TEST(FirstHit, SmallAndLargeSpheres) {
  for (double iso : {0.2, 0.8}) {
    const Measured m = measure(iso, 0.5, 8, 64);
    EXPECT_GT(m.hits, 50) << iso;
    EXPECT_EQ(m.maskMismatches, 0) << iso;
    EXPECT_LT(m.maxRadialErr, 0.1 * m.step) << iso;
    EXPECT_LT(m.maxNormalDeg, 3.0) << iso;
  }
}

TEST(FirstHit, SubPixelJitterMovesTheSample) {
  // The closed form follows the jittered rays: if the shader ignored the offset, positions
  // would be off by a fraction of a pixel (about 0.005 world units here), far above the bound.
  const Measured m = measure(0.5, 0.5, 8, 64, {0.1, 0.85});
  EXPECT_GT(m.hits, 500);
  EXPECT_LT(m.maxRadialErr, 0.05 * m.step);
  EXPECT_LT(m.rmsPosErr, 0.05 * m.step);
}

TEST(FirstHit, EmptySpaceSkippingChangesNothingButTheWork) {
  // Two nested surfaces, dims that are not multiples of the brick size, oblique views: the
  // skipping march takes exactly the samples the plain march takes, so the G-buffers agree
  // bit for bit. (llvmpipe guarantees that: both variants' arithmetic compiles identically. A
  // GPU compiler may fuse or reorder it differently per variant; there, compare within a few
  // ulps.)
  auto gbuffer = [](bool skip, const std::string& camera) {
    test::TempDir dir;
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(
        "strata: 1\nname: skip\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [40, 57, 33], spacing: [1, 0.8, 1.5]}\n"
        "  cam: {type: Camera, width: 48, height: 40, " +
            camera +
            "}\n"
            "  surf: {type: Surfaces, iso: [0.3, 0.7]}\n"
            "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf, skip_empty: " +
            std::string(skip ? "true" : "false") +
            "}\n"
            "  comp: {type: Composite, layers: [hit.mask]}\n"
            "  out: {type: Output, image: comp, path: o.exr}\n",
        dir.path().string()));
    RunSettings rs;
    rs.outputDir = dir.path().string();
    const RunReport r = exec.run(rs);
    auto hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
    return std::tuple{test::readTexture(*hit->position), test::readTexture(*hit->normal),
                      r.samples.at("hit.volume_samples_per_ray")};
  };
  for (const char* camera : {"azimuth: 33, elevation: 21, distance: 1.4",
                             "azimuth: -70, elevation: -40, distance: 0.9, fov: 70",
                             "azimuth: 10, elevation: 5, distance: 0.05, fov: 100"}) {
    const auto [p0, n0, s0] = gbuffer(false, camera);
    const auto [p1, n1, s1] = gbuffer(true, camera);
    EXPECT_LE(s1, s0) << camera;
    // From outside the sphere the air is skipped (inside, the wall is too close to skip to).
    if (std::string(camera).find("distance: 1.4") != std::string::npos) {
      EXPECT_LT(s1, s0 * 0.7);
    }
    int hits = 0;
    for (size_t i = 0; i < p0.rgba.size(); ++i)
      ASSERT_EQ(p0.rgba[i], p1.rgba[i]) << camera << " " << i;
    for (size_t i = 0; i < n0.rgba.size(); ++i)
      ASSERT_EQ(n0.rgba[i], n1.rgba[i]) << camera << " " << i;
    for (size_t i = 3; i < p0.rgba.size(); i += 4) hits += p0.rgba[i] >= 0;
    EXPECT_GT(hits, 100) << camera;
  }
}
