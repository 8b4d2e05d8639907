// Cut-aways through every march, each against the test's own geometry on the procedural sphere
// (field 1 − 2|x|: normalized isovalue c is the sphere of radius (1 − c)/2): a plane's caps lie on
// the plane with its normal; with caps off nothing visible lies in the removed region; AO on a
// hemisphere's flat cap and on an inner sphere seen through an opening; a per-surface cut shows
// the inner surface as a graph of it alone does; Transmission's attenuation through what a
// physical cut leaves; and the bit-for-bit claims (skipping, a cut that removes nothing, camera
// mode's light).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "light_cache.h"
#include "support/scene_run.h"

using namespace strata;
using glm::dvec3;
using test::Scene;

namespace {

// The shader's primary ray through pixel (x, y), in double precision.
dvec3 rayDir(const CameraResource& c, int x, int y) {
  const double tanHalf = std::tan(glm::radians(double(c.fovYDeg)) / 2);
  const double sx = (2.0 * (x + c.jitter.x) / c.width - 1.0) * tanHalf;
  const double sy = (1.0 - 2.0 * (y + c.jitter.y) / c.height) * tanHalf;
  return glm::normalize(dvec3(c.forward) + sx * dvec3(c.right) + sy * dvec3(c.up));
}

dvec3 xyz(const float* v) {
  return dvec3(v[0], v[1], v[2]);
}

const char* kOutput =
    "  comp: {type: Composite, layers: [hit.mask]}\n"
    "  out: {type: Output, image: comp, path: o.exr, layers: [";

std::string output(const std::string& layers) {
  return kOutput + layers + "]}\n";
}

// One sphere of iso 0.5 (radius 0.25), the plane z = h removing what lies above.
std::string hemisphere(double h, const std::string& cutaway, const std::string& extra = "") {
  return "  surf: {type: Surfaces, iso: [0.5], units: normalized}\n"
         "  lid: {type: CutPlane, space: world, point: [0, 0, " +
         std::to_string(h) +
         "], normal: [0, 0, 1]}\n"
         "  cv: {type: Cutaway, volume: vol, cuts: [{input: lid}]" +
         cutaway +
         "}\n"
         "  hit: {type: FirstHit, volume: cv, camera: cam, surfaces: surf}\n" +
         extra;
}

TEST(Cutaway, PlaneCapsLieOnThePlaneWithItsNormal) {
  const double h = 0.05, R = 0.25;
  Scene s(hemisphere(h, "") + output("hit.cap"), "azimuth: 30, elevation: 50, distance: 1.6", 48,
          64);
  auto hit = s.hit();
  const auto pos = test::readTexture(*hit->position), nrm = test::readTexture(*hit->normal),
             dep = test::readTexture(*hit->depth), cap = test::readTexture(*hit->cap);
  const CameraResource& c = *hit->camera;
  const dvec3 o(c.position);
  const double disc = std::sqrt(R * R - h * h);  // the cap's radius on the plane
  int inside = 0, caps = 0;
  double worstZ = 0, worstDepth = 0, worstNormal = 0;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const dvec3 d = rayDir(c, x, y);
      const double t = (h - o.z) / d.z;
      const dvec3 q = o + t * d;
      const double r = glm::length(glm::dvec2(q.x, q.y));
      if (cap.at(x, y)[0] == 1.0f) {
        ++caps;
        worstZ = std::max(worstZ, std::fabs(pos.at(x, y)[2] - h));
        worstDepth =
            std::max(worstDepth, std::fabs(dep.at(x, y)[0] - t * glm::dot(d, dvec3(c.forward))));
        worstNormal = std::max(worstNormal, 1 - glm::dot(xyz(nrm.at(x, y)), dvec3(0, 0, 1)));
        EXPECT_LT(r, disc + 2.0 / 64) << x << ", " << y;  // never outside the disc
      }
      // Well inside the disc (a voxel and a half from its rim), every ray meets the cap.
      if (r < disc - 1.5 / 64) {
        ++inside;
        EXPECT_EQ(cap.at(x, y)[0], 1.0f) << x << ", " << y;
        EXPECT_EQ(pos.at(x, y)[3], 0.0f) << "the cap carries its surface's index";
      }
    }
  std::cout << "caps: " << caps << " pixels (" << inside << " well inside), worst |z - h| "
            << worstZ << ", depth " << worstDepth << ", 1 - n.z " << worstNormal << "\n";
  EXPECT_GT(inside, 300);
  // The secant step on the plane's exact distance lands on it: float rounding only.
  EXPECT_LT(worstZ, 1e-5);
  EXPECT_LT(worstDepth, 1e-4);
  EXPECT_LT(worstNormal, 1e-6);
}

TEST(Cutaway, WithCapsOffNothingVisibleLiesInTheRemovedRegion) {
  const double h = 0.05, R = 0.25;
  Scene s(hemisphere(h, ", caps: false") + output("hit.cap"),
          "azimuth: 30, elevation: 50, distance: 1.6", 48, 64);
  auto hit = s.hit();
  const auto pos = test::readTexture(*hit->position), cap = test::readTexture(*hit->cap),
             nrm = test::readTexture(*hit->normal);
  const CameraResource& c = *hit->camera;
  int hits = 0, inner = 0;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      EXPECT_EQ(cap.at(x, y)[0], 0.0f);
      if (pos.at(x, y)[3] < 0) continue;
      ++hits;
      const dvec3 p = xyz(pos.at(x, y));
      EXPECT_LE(p.z, h + 1e-6) << x << ", " << y;  // outside the removed half-space
      // Through the opening the ray sees the sphere's inside: its normal, turned to the viewer,
      // points inward.
      if (glm::dot(xyz(nrm.at(x, y)), p) < 0) ++inner;
    }
  std::cout << "caps off: " << hits << " hits, " << inner << " on the inner wall\n";
  EXPECT_GT(hits, 300);
  EXPECT_GT(inner, 200);
  (void)R;
}

TEST(Cutaway, CombinedShapesRemoveTheirUnionOrTheirIntersection) {
  // Two planes, x > 0.02 and y > 0.02 removed: their union leaves three quadrants' worth less,
  // their intersection removes one quadrant. Every visible point lies in what remains, and every
  // cap faces along one of the planes' normals.
  for (const std::string combine : {"union", "intersection"}) {
    Scene s(
        "  surf: {type: Surfaces, iso: [0.5], units: normalized}\n"
        "  px: {type: CutPlane, space: world, point: [0.02, 0, 0], normal: [1, 0, 0]}\n"
        "  py: {type: CutPlane, space: world, point: [0, 0.02, 0], normal: [0, 1, 0]}\n"
        "  cv: {type: Cutaway, volume: vol, cuts: [{input: px}, {input: py}], combine: " +
            combine +
            "}\n"
            "  hit: {type: FirstHit, volume: cv, camera: cam, surfaces: surf}\n" +
            output("hit.cap"),
        "azimuth: 45, elevation: 30, distance: 1.6", 40, 64);
    auto hit = s.hit();
    const auto pos = test::readTexture(*hit->position), nrm = test::readTexture(*hit->normal),
               cap = test::readTexture(*hit->cap);
    int caps[2] = {0, 0}, hits = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        if (pos.at(x, y)[3] < 0) continue;
        ++hits;
        const dvec3 p = xyz(pos.at(x, y));
        const bool inX = p.x > 0.02 + 1e-5, inY = p.y > 0.02 + 1e-5;
        EXPECT_FALSE(combine == "union" ? inX || inY : inX && inY)
            << combine << " " << x << ", " << y;
        if (cap.at(x, y)[0] == 1.0f) {
          const dvec3 n = xyz(nrm.at(x, y));
          const bool alongX = std::fabs(std::fabs(n.x) - 1) < 1e-4,
                     alongY = std::fabs(std::fabs(n.y) - 1) < 1e-4;
          EXPECT_TRUE(alongX || alongY) << combine << " " << x << ", " << y;
          ++caps[alongX ? 0 : 1];
        }
      }
    std::cout << combine << ": " << hits << " hits, caps " << caps[0] << " facing x, " << caps[1]
              << " facing y\n";
    EXPECT_GT(caps[0], 30) << combine;
    EXPECT_GT(caps[1], 30) << combine;
  }
}

TEST(Cutaway, PhysicalAoOnAHemispheresFlatCapIsOne) {
  // From the cap every hemisphere ray leaves into the removed half: nothing blocks it. Removed
  // for the camera only, the same rays run through the sphere's material and cross its surface
  // on the way out (reach 40 voxels > the diameter): all blocked, but at the rim, where the
  // start (a voxel off the cap) may lie outside the sphere already.
  const std::string ao =
      "  ao: {type: AmbientOcclusion, hit: hit, rays: 16, steps: 10, step_length: 4}\n";
  for (const std::string light : {"physical", "camera"}) {
    Scene s(hemisphere(0.0, ", light: " + light, ao) + output("hit.cap, ao"),
            "azimuth: 20, elevation: 70, distance: 1.6", 33, 64);
    const auto cap = s.image("hit", "cap"), occl = s.image("ao", "ao");
    const auto pos = test::readTexture(*s.hit()->position);
    int caps = 0;
    double lo = 1, hi = 0;
    for (int y = 0; y < 33; ++y)
      for (int x = 0; x < 33; ++x) {
        if (cap.at(x, y)[0] != 1.0f) continue;
        if (light == "camera" &&
            glm::length(glm::dvec2(pos.at(x, y)[0], pos.at(x, y)[1])) > 0.25 - 2.0 / 64)
          continue;
        ++caps;
        lo = std::min(lo, double(occl.at(x, y)[0]));
        hi = std::max(hi, double(occl.at(x, y)[0]));
      }
    std::cout << light << " AO on the cap: " << caps << " pixels, range [" << lo << ", " << hi
              << "]\n";
    EXPECT_GT(caps, 120);
    if (light == "physical") {
      EXPECT_EQ(lo, 1.0);
    } else {
      EXPECT_EQ(hi, 0.0);
    }
  }
}

// Nested spheres, iso 0.3 (radius 0.35, the skin) and 0.6 (radius 0.2, the brain), the skin
// opened above z = h; AO reaching past the skin.
const double kH = 0.05, kOuter = 0.35, kInner = 0.2;
std::string nested(const std::string& cutaway, const std::string& iso = "[0.3, 0.6]",
                   const std::string& material =
                       "kd: [0.7, 0.5], color: [[0.9, 0.6, 0.4], "
                       "[0.4, 0.5, 0.9]], ks: [0.2, 0.6]") {
  const std::string vol = cutaway.empty() ? "vol" : "cv";
  return "  surf: {type: Surfaces, iso: " + iso + ", units: normalized, " + material +
         "}\n"
         "  lid: {type: CutPlane, space: world, point: [0, 0, " +
         std::to_string(kH) +
         "], normal: [0, 0, 1]}\n"
         "  cv: {type: Cutaway, volume: vol, cuts: [{input: lid}], only: [0], surfaces: surf" +
         cutaway +
         "}\n"
         "  hit: {type: FirstHit, volume: " +
         vol +
         ", camera: cam, surfaces: surf}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
         "specular_samples: 4}\n"
         "  ao: {type: AmbientOcclusion, hit: hit, rays: 64, steps: 16, step_length: 4}\n";
}
const char* kNestedView = "azimuth: 25, elevation: 55, distance: 1.7";

TEST(Cutaway, APerSurfaceCutShowsTheInnerSurfaceAsAGraphOfItAlone) {
  Scene cut(nested(", caps: false") + output("beauty.diffuse, beauty.specular"), kNestedView, 40,
            64);
  // The inner surface alone, with the inner material, no cut.
  Scene alone(nested("", "[0.6]", "kd: [0.5], color: [[0.4, 0.5, 0.9]], ks: [0.6]") +
                  output("beauty.diffuse, beauty.specular"),
              kNestedView, 40, 64);
  auto a = cut.hit(), b = alone.hit();
  const auto pa = test::readTexture(*a->position), pb = test::readTexture(*b->position);
  const auto na = test::readTexture(*a->normal), nb = test::readTexture(*b->normal);
  const auto da = test::readTexture(*a->depth), db = test::readTexture(*b->depth);
  const auto fa = cut.image("beauty", "diffuse"), fb = alone.image("beauty", "diffuse");
  const auto sa = cut.image("beauty", "specular"), sb = alone.image("beauty", "specular");
  int inner = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      if (pa.at(x, y)[3] != 1.0f) continue;
      ++inner;
      EXPECT_EQ(pb.at(x, y)[3], 0.0f);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(pa.at(x, y)[k], pb.at(x, y)[k]) << x << ", " << y;
        EXPECT_EQ(na.at(x, y)[k], nb.at(x, y)[k]) << x << ", " << y;
        EXPECT_EQ(fa.at(x, y)[k], fb.at(x, y)[k]) << x << ", " << y;
        EXPECT_EQ(sa.at(x, y)[k], sb.at(x, y)[k]) << x << ", " << y;
      }
      EXPECT_EQ(da.at(x, y)[0], db.at(x, y)[0]);
    }
  std::cout << "inner surface through the opening: " << inner << " pixels\n";
  EXPECT_GT(inner, 150);
}

// From p (normal n) on the inner sphere, the fraction of uniform hemisphere directions that
// leave the outer sphere above the plane: where it is removed, so they see the sky; below, they
// cross the plane inside the skin's material first, the cap, and are blocked. A fixed
// quadrature: stratified in cos θ and φ about n.
double openFraction(const dvec3& p, const dvec3& n) {
  const dvec3 a = std::fabs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  const dvec3 u = glm::normalize(glm::cross(n, a)), v = glm::cross(n, u);
  const int N = 96;
  int open = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double ct = (i + 0.5) / N, st = std::sqrt(1 - ct * ct), ph = 2 * M_PI * (j + 0.5) / N;
      const dvec3 d = ct * n + st * (std::cos(ph) * u + std::sin(ph) * v);
      const double b = glm::dot(p, d), t = -b + std::sqrt(b * b - glm::dot(p, p) + kOuter * kOuter);
      open += (p + t * d).z > kH;
    }
  return double(open) / (N * N);
}

TEST(Cutaway, AoThroughTheOpeningIsTheUncutOnesForTheCameraAndOpenerWhenPhysical) {
  // Uncut, every ray from the inner sphere meets the skin within its reach (64 voxels > 0.55):
  // AO 0. Removed for the camera only, the light still sees the skin whole: AO stays 0.
  // Physical, the rays through the opening are open: AO is the opening's share of the
  // hemisphere, integrated here from the hit itself (offset one voxel along the normal).
  for (const std::string light : {"camera", "physical"}) {
    Scene s(nested(", light: " + light) + output("ao"), kNestedView, 40, 64);
    auto hit = s.hit();
    const auto pos = test::readTexture(*hit->position), nrm = test::readTexture(*hit->normal),
               cap = test::readTexture(*hit->cap);
    const auto occl = s.image("ao", "ao");
    int n = 0;
    double sum = 0, expect = 0, worst = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        if (pos.at(x, y)[3] != 1.0f || cap.at(x, y)[0] != 0.0f) continue;
        const dvec3 p = xyz(pos.at(x, y)), nn = glm::normalize(xyz(nrm.at(x, y)));
        if (glm::dot(nn, glm::normalize(p)) < 0.9) continue;  // grazing views of the dome
        ++n;
        const double ao = occl.at(x, y)[0];
        sum += ao;
        if (light == "camera") {
          EXPECT_EQ(ao, 0.0) << x << ", " << y;
        } else {
          const double f = openFraction(p + nn / 64.0, nn);
          expect += f;
          worst = std::max(worst, std::fabs(ao - f));
        }
      }
    ASSERT_GT(n, 100);
    if (light == "physical") {
      // 64 rays a pixel: the mean of n pixels has σ ≤ 0.5/√(64 n) ≈ 0.005; the march sees the
      // plane between samples 4 voxels apart, the skin's rim within a voxel.
      std::cout << "physical AO through the opening: " << sum / n << " vs " << expect / n
                << " integrated, " << n << " pixels, worst pixel " << worst << "\n";
      EXPECT_GT(expect / n, 0.2);  // the opening is a real share of the sky
      EXPECT_NEAR(sum / n, expect / n, 0.02);
      EXPECT_LT(worst, 0.3);
    }
  }
}

TEST(Cutaway, TransmissionThroughWhatAPhysicalCutLeaves) {
  // A medium of constant opacity fills the box; the lower half (z < 0) is removed. Seen from
  // above, Transmission's narrow lobe (q 1e6) runs straight on from the hit: T = exp(−σ L),
  // L the way to the box's exit, cut short where it enters the removed half (physical); for the
  // camera only, the light sees the medium whole (the claims test's T, bit for bit).
  const double sigma = -std::log(1 - 0.02) * 96, kt = 0.8;
  auto graph = [](const std::string& cutaway) {
    return "  surf: {type: Surfaces, iso: [0.5], kt: 0.8, q: 1e6, threshold: 0.99}\n"
           "  floor: {type: CutPlane, space: world, point: [0, 0, 0], normal: [0, 0, -1]}\n"
           "  cv: {type: Cutaway, volume: vol, cuts: [{input: floor}]" +
           cutaway +
           "}\n"
           "  hit: {type: FirstHit, volume: " +
           (cutaway.empty() ? "vol" : "cv") +
           ", camera: cam, surfaces: surf}\n"
           "  tf: {type: TransferFunction, opacity: [[0, 0.02], [1, 0.02]]}\n"
           "  sky: {type: Environment, kind: uniform, color: [1, 1, 1]}\n"
           "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 4, "
           "step: 0.25}\n"
           "  comp: {type: Composite, layers: [glow]}\n"
           "  out: {type: Output, image: comp, path: o.exr}\n";
  };
  const std::string view = "azimuth: 30, elevation: 60, distance: 1.6";
  Scene uncut(graph(""), view);
  Scene cameraOnly(graph(", light: camera"), view);
  Scene cutPhysical(graph(", light: physical"), view);
  const auto u = uncut.image("glow", "transmission"), cm = cameraOnly.image("glow", "transmission"),
             ph = cutPhysical.image("glow", "transmission");
  auto hit = cutPhysical.hit();
  const auto pos = test::readTexture(*hit->position);
  const dvec3 eye = test::eyeAt(30, 60, 1.6);
  int hits = 0;
  double worst = 0;
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x) {
      if (pos.at(x, y)[3] < 0) continue;
      ++hits;
      EXPECT_EQ(cm.at(x, y)[0], u.at(x, y)[0]) << "camera mode leaves the light alone";
      const dvec3 p = xyz(pos.at(x, y)), d = glm::normalize(p - eye);
      ASSERT_GT(p.z, 0.0);
      const double L = std::min(test::boxExit(p, d), d.z < 0 ? -p.z / d.z : 1e30);
      const double expect = kt * std::exp(-sigma * L);
      // Half a step of optical depth where the march enters the removed half, and float sums.
      const double rel = std::fabs(ph.at(x, y)[0] - expect) / expect;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 5e-3) << x << ", " << y << ": " << ph.at(x, y)[0] << " vs " << expect;
    }
  std::cout << "transmission through the cut: " << hits << " hits, worst relative error " << worst
            << "\n";
  EXPECT_GT(hits, 200);
}

// The nested spheres in a medium, the skin opened above z = h, every scattering pass on them.
std::string scattering(const std::string& light) {
  return nested(", light: " + light) +
         "  tf: {type: TransferFunction, opacity: [[0, 0], [0.25, 0], [0.3, 0.05], [1, 0.1]]}\n"
         "  cache: {type: LightCache, volume: cv, transfer: tf, environment: sky, resolution: 8, "
         "directions: 32}\n"
         "  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 4, secondary: "
         "2}\n"
         "  fast: {type: FastScatter, hit: hit, environment: sky, transfer: tf, light_cache: "
         "cache, "
         "primary: 4}\n"
         "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 4}\n" +
         output("sss, fast, glow");
}

std::vector<float> readCache(const Scene& s) {
  auto c =
      std::dynamic_pointer_cast<const nodes::LightCacheResource>(s.exec.output("cache", "cache"));
  const gl::Texture& t = *c->coefficients;
  std::vector<float> v(size_t(t.width()) * t.height() * t.depth() * 4);
  glGetTextureImage(t.id(), 0, GL_RGBA, GL_FLOAT, GLsizei(v.size() * sizeof(float)), v.data());
  return v;
}

TEST(Cutaway, ThePhysicalCutLetsLightInForEveryScatteringPass) {
  Scene camera(scattering("camera"), kNestedView, 24, 64);
  Scene physical(scattering("physical"), kNestedView, 24, 64);
  // The cache's transmittance term (alpha of the constant harmonic, a positive sum of T over a
  // fixed set of directions per point): removing material only lowers the optical depth, so it
  // never falls, and rises where rays cross the opening.
  const auto a = readCache(camera), b = readCache(physical);
  ASSERT_EQ(a.size(), b.size());
  const size_t points = a.size() / 4 / 9;  // the first of 9 coefficient slabs is c_00
  int rose = 0;
  for (size_t i = 0; i < points; ++i) {
    EXPECT_GE(b[i * 4 + 3], a[i * 4 + 3] * (1 - 1e-6f)) << i;
    rose += b[i * 4 + 3] > a[i * 4 + 3] * 1.01f;
  }
  EXPECT_GT(rose, int(points / 20));
  // Every layer renders (finite) and sees the cut where the light does.
  for (const char* layer : {"sss", "fast", "glow"}) {
    const std::string port = std::string(layer) == "glow" ? "transmission" : "scatter";
    const auto pc = camera.image(layer, port), pp = physical.image(layer, port);
    double sc = 0, sp = 0;
    for (size_t i = 0; i < pc.rgba.size(); ++i) {
      ASSERT_TRUE(std::isfinite(pp.rgba[i])) << layer;
      sc += pc.rgba[i];
      sp += pp.rgba[i];
    }
    std::cout << layer << ": sum " << sc << " camera, " << sp << " physical\n";
    EXPECT_NE(pc.rgba, pp.rgba) << layer;
  }
}

// Bit-for-bit claims.
bool sameTexture(const gl::Texture& a, const gl::Texture& b) {
  return test::readTexture(a).rgba == test::readTexture(b).rgba;
}

TEST(Cutaway, SkippingGivesTheSameImagesAndSkipsRemovedBricks) {
  // An octant removed from the nested spheres (every surface), caps on, light physical: the
  // removed bricks are skipped, the images identical.
  auto graph = [](bool skip) {
    const std::string s = skip ? "true" : "false";
    return "  surf: {type: Surfaces, iso: [0.3, 0.6], units: normalized}\n"
           "  corner: {type: CutBox, min: [0.5, 0.5, 0.5], max: [1, 1, 1], invert: true}\n"
           "  cv: {type: Cutaway, volume: vol, cuts: [{input: corner}], surfaces: surf}\n"
           "  hit: {type: FirstHit, volume: cv, camera: cam, surfaces: surf, skip_empty: " +
           s +
           "}\n"
           "  ao: {type: AmbientOcclusion, hit: hit, rays: 8, steps: 12, step_length: 2, "
           "skip_empty: " +
           s + "}\n" + output("ao, hit.cap");
  };
  Scene on(graph(true), "azimuth: 40, elevation: 30, distance: 1.6", 40, 64);
  Scene off(graph(false), "azimuth: 40, elevation: 30, distance: 1.6", 40, 64);
  auto a = on.hit(), b = off.hit();
  EXPECT_TRUE(sameTexture(*a->position, *b->position));
  EXPECT_TRUE(sameTexture(*a->normal, *b->normal));
  EXPECT_TRUE(sameTexture(*a->depth, *b->depth));
  EXPECT_TRUE(sameTexture(*a->cap, *b->cap));
  EXPECT_EQ(on.image("ao", "ao").rgba, off.image("ao", "ao").rgba);
  const int64_t skipped = on.report.samples.at("hit.volume_samples_per_ray");
  const int64_t plain = off.report.samples.at("hit.volume_samples_per_ray");
  std::cout << "octant cut: " << skipped << " volume samples per camera ray skipping, " << plain
            << " without\n";
  EXPECT_LT(skipped, plain);
}

TEST(Cutaway, ACutThatRemovesNothingRendersBitForBit) {
  // A sphere far outside the box removes nothing: FirstHit, IsoBeauty and a physical AO equal
  // the uncut graph's; so does a camera-only cut's AO where the camera sees the same hits.
  auto graph = [](const std::string& volume) {
    return "  surf: {type: Surfaces, iso: [0.3, 0.6], units: normalized}\n"
           "  far: {type: CutSphere, space: world, center: [3, 3, 3], radius: 0.5}\n"
           "  cv: {type: Cutaway, volume: vol, cuts: [{input: far}]}\n"
           "  hit: {type: FirstHit, volume: " +
           volume +
           ", camera: cam, surfaces: surf}\n"
           "  sky: {type: Environment, kind: gradient}\n"
           "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
           "specular_samples: 4}\n"
           "  ao: {type: AmbientOcclusion, hit: hit, rays: 8}\n" +
           output("ao, beauty.diffuse, beauty.specular");
  };
  Scene plain(graph("vol"), "azimuth: 30, elevation: 20, distance: 1.6");
  Scene cut(graph("cv"), "azimuth: 30, elevation: 20, distance: 1.6");
  EXPECT_TRUE(sameTexture(*plain.hit()->position, *cut.hit()->position));
  EXPECT_TRUE(sameTexture(*plain.hit()->normal, *cut.hit()->normal));
  EXPECT_TRUE(sameTexture(*plain.hit()->depth, *cut.hit()->depth));
  EXPECT_EQ(plain.image("ao", "ao").rgba, cut.image("ao", "ao").rgba);
  EXPECT_EQ(plain.image("beauty", "diffuse").rgba, cut.image("beauty", "diffuse").rgba);
  EXPECT_EQ(plain.image("beauty", "specular").rgba, cut.image("beauty", "specular").rgba);
}

}  // namespace
