// What the docs say about the scene, checked with this test's own math and never through
// the code under test: where the camera puts a world point (azimuth, elevation, distance, fov,
// target and the image's aspect), where a raw volume's voxels sit in the world, what Output's
// N, P and depth.Z channels hold, the environment map's layout, `rotate` and `intensity`, and
// the PNG's exposure and sRGB.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

// The camera as the README defines it: Z-up world, an orbit about `target` at `distance`;
// azimuth 0 looks from +Y and 90 from +X (a compass bearing), elevation above the horizon;
// `fov` is vertical; pixel (0, 0) is the top-left corner and rays go through pixel centres.
struct OwnCamera {
  glm::dvec3 eye, forward, right, up;
  double tanHalf, aspect;
  int width, height;
  OwnCamera(double azimuthDeg, double elevationDeg, double distance, double fovDeg,
            glm::dvec3 target, int w, int h)
      : width(w), height(h) {
    const double az = azimuthDeg * M_PI / 180, el = elevationDeg * M_PI / 180;
    eye = target + distance * glm::dvec3(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                                         std::sin(el));
    forward = glm::normalize(target - eye);
    right = glm::normalize(glm::cross(forward, glm::dvec3(0, 0, 1)));
    up = glm::cross(right, forward);
    tanHalf = std::tan(fovDeg * M_PI / 360);
    aspect = double(w) / h;
  }
  glm::dvec3 ray(int x, int y) const {
    const double sx = (2.0 * (x + 0.5) / width - 1.0) * tanHalf * aspect;
    const double sy = (1.0 - 2.0 * (y + 0.5) / height) * tanHalf;
    return glm::normalize(forward + sx * right + sy * up);
  }
  glm::dvec2 project(const glm::dvec3& p) const {  // continuous pixel coordinates
    const glm::dvec3 q = p - eye;
    const double z = glm::dot(q, forward);
    return {(glm::dot(q, right) / (z * tanHalf * aspect) + 1) / 2 * width,
            (1 - glm::dot(q, up) / (z * tanHalf)) / 2 * height};
  }
};

// A raw float32 volume whose field is a ball: 1 − |x − c| / rho in world units, placed by the
// README's rule (a box centred at the origin, longest side 1, spacing sets the aspect; voxel
// centres at (i + 0.5) / n of the box).
struct Ball {
  glm::ivec3 dims{80, 60, 40};
  glm::dvec3 spacing{1, 1, 1.5};
  glm::dvec3 centre{0.21, -0.14, 0.09};
  double rho = 0.16;  // iso 0.5: a ball of radius rho / 2 = 0.08
  glm::dvec3 extent() const {
    const glm::dvec3 s = glm::dvec3(dims) * spacing;
    return s / std::max(s.x, std::max(s.y, s.z));
  }
  void write(const std::string& path) const {
    std::vector<float> v;
    const glm::dvec3 e = extent();
    for (int z = 0; z < dims.z; ++z)
      for (int y = 0; y < dims.y; ++y)
        for (int x = 0; x < dims.x; ++x) {
          const glm::dvec3 p = ((glm::dvec3(x, y, z) + 0.5) / glm::dvec3(dims) - 0.5) * e;
          v.push_back(float(std::max(0.0, 1.0 - glm::length(p - centre) / rho)));
        }
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * 4));
  }
  std::string node() const {
    return "{type: Volume, path: ball.raw, dims: [80, 60, 40], voxel: float32, spacing: [1, 1, "
           "1.5], window: [0, 1]}";
  }
};

// First hit of ray (o, d) with the sphere |x − c| = r; false on a miss.
bool hitSphere(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r, double& t,
               double& disc) {
  const double b = glm::dot(o - c, d);
  disc = b * b - (glm::dot(o - c, o - c) - r * r);
  if (disc < 0) return false;
  t = -b - std::sqrt(disc);
  return t > 0;
}

}  // namespace

TEST(Claims, CameraAndVoxelPlacementPutAKnownWorldPointWhereTheTestsProjectionDoes) {
  // An off-centre ball in an anisotropic raw volume, seen off-axis, off-target, in a wide
  // image: every pixel's hit (or miss) and hit position must follow this test's own rays. A
  // mirrored axis, a swapped azimuth sense, a wrong aspect or voxel placement moves the ball
  // by many pixels.
  test::TempDir dir;
  const Ball ball;
  ball.write(dir.file("ball.raw"));
  const int W = 72, H = 40;
  const OwnCamera cam(124, -18, 0.8, 34, {0.1, 0.1, 0.15}, W, H);
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(
      "strata: 1\nname: cam\nnodes:\n  vol: " + ball.node() +
          "\n"
          "  cam: {type: Camera, width: 72, height: 40, azimuth: 124, elevation: -18, distance: "
          "0.8, fov: 34, target: [0.1, 0.1, 0.15]}\n"
          "  surf: {type: Surfaces, iso: [0.5]}\n"
          "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf, step: 0.25}\n"
          "  comp: {type: Composite, layers: [hit.mask]}\n"
          "  out: {type: Output, image: comp, path: o.exr, layers: [hit.position, hit.normal, "
          "hit.depth]}\n",
      dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  exec.run(rs);
  const io::Image exr = io::readImage(dir.file("o.exr"));
  const double r = ball.rho / 2, voxel = ball.extent().x / ball.dims.x;
  const double longest = ball.extent().z / ball.dims.z;  // spacing 1.5: the long voxel side
  int hits = 0, agree = 0, nearRim = 0;
  double worstPos = 0, worstDepth = 0, worstNormalDeg = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double t = 0, disc = 0;
      const glm::dvec3 d = cam.ray(x, y);
      const bool own = hitSphere(cam.eye, d, ball.centre, r, t, disc);
      const bool measured = exr.at(x, y, exr.channelIndex("A")) > 0;
      // Rays within a voxel of the silhouette may go either way (trilinear field).
      if (std::sqrt(std::fabs(disc)) < voxel) {
        ++nearRim;
        continue;
      }
      EXPECT_EQ(own, measured) << "pixel " << x << ", " << y;
      agree += own == measured;
      if (!own || !measured) continue;
      const glm::dvec3 p = cam.eye + t * d;
      // Grazing hits have ill-conditioned positions; judge the well-posed ones.
      if (-glm::dot(d, glm::normalize(p - ball.centre)) < 0.2) continue;
      ++hits;
      const glm::dvec3 q(exr.at(x, y, exr.channelIndex("P.X")),
                         exr.at(x, y, exr.channelIndex("P.Y")),
                         exr.at(x, y, exr.channelIndex("P.Z")));
      const glm::dvec3 n(exr.at(x, y, exr.channelIndex("N.X")),
                         exr.at(x, y, exr.channelIndex("N.Y")),
                         exr.at(x, y, exr.channelIndex("N.Z")));
      worstPos = std::max(worstPos, glm::length(p - q));
      // Depth is camera-space Z: along the view axis, not along the ray.
      worstDepth = std::max(worstDepth, std::fabs(glm::dot(p - cam.eye, cam.forward) -
                                                  exr.at(x, y, exr.channelIndex("depth.Z"))));
      const double cosN = glm::dot(glm::normalize(n), glm::normalize(p - ball.centre));
      worstNormalDeg = std::max(worstNormalDeg, std::acos(std::min(1.0, cosN)) * 180 / M_PI);
    }
  // The ball's centre itself lands where the projection says: the hit pixels' centroid.
  const glm::dvec2 c = cam.project(ball.centre);
  double cx = 0, cy = 0;
  int n = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (exr.at(x, y, exr.channelIndex("A")) > 0) {
        cx += x + 0.5;
        cy += y + 0.5;
        ++n;
      }
  std::cout << "camera: ball centre projects to (" << c.x << ", " << c.y << "), hit centroid ("
            << cx / n << ", " << cy / n << "); " << hits << " hits, " << nearRim
            << " rim rays; worst position " << worstPos << ", depth " << worstDepth << ", normal "
            << worstNormalDeg << " deg\n";
  ASSERT_GT(hits, 120);
  EXPECT_LT(c.x, 0.4 * W);  // the scene is not symmetric about the image centre
  // Perspective moves a ball's silhouette centroid off its centre's image by a fraction of a
  // pixel at this size (r / distance ≈ 0.08).
  EXPECT_NEAR(cx / n, c.x, 0.5);
  EXPECT_NEAR(cy / n, c.y, 0.5);
  // Positions on the own ray within a quarter of the longest voxel side of the analytic ball
  // (what remains is the trilinear reconstruction of a ball 4 to 6 voxels across); normals
  // from central differences within 3 degrees.
  EXPECT_LT(worstPos, 0.25 * longest);
  EXPECT_LT(worstDepth, 0.25 * longest);
  EXPECT_LT(worstNormalDeg, 3.0);
}

namespace {

// The map's layout as Blender's (Cycles' direction_to_equirectangular): column u and row v
// (from the top) look along  φ = π − 2πu (φ the azimuth from +X towards +Y), θ = π·v from +Z.
// `rotate` turns the environment counter-clockwise about +Z seen from above (right-handed):
// light that came from d comes from R(rotate)·d.
glm::dvec3 mapDirection(double u, double v) {
  const double phi = M_PI - 2 * M_PI * u, theta = M_PI * v;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

struct LobeMap {
  int w = 96, h = 48;
  glm::dvec3 light = mapDirection(0.3, 0.35);  // a bright lobe above the horizon
  double at(double u, double v) const {        // radiance at texel centres
    return 0.05 + 4.0 * std::pow(std::max(0.0, glm::dot(mapDirection(u, v), light)), 6);
  }
  void write(const std::string& path) const {
    io::Image img;
    img.width = w;
    img.height = h;
    img.channels = {"R", "G", "B"};
    img.floatChannel = {true, true, true};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double L = at((x + 0.5) / w, (y + 0.5) / h);
        for (double k : {1.0, 0.8, 0.6}) img.pixels.push_back(float(k * L));
      }
    io::writeImage(path, img);
  }
  // GL_LINEAR over the map: repeat in u, clamp in v (as the Environment node sets it).
  double bilinear(double u, double v) const {
    const double fx = u * w - 0.5, fy = std::clamp(v * h - 0.5, 0.0, h - 1.0);
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const double ax = fx - x0, ay = fy - y0;
    auto texel = [&](int x, int y) {
      x = ((x % w) + w) % w;
      y = std::clamp(y, 0, h - 1);
      return at((x + 0.5) / w, (y + 0.5) / h);
    };
    return (1 - ay) * ((1 - ax) * texel(x0, y0) + ax * texel(x0 + 1, y0)) +
           ay * ((1 - ax) * texel(x0, y0 + 1) + ax * texel(x0 + 1, y0 + 1));
  }
  // (1/π)∫ L(R⁻¹ω) max(0, n·ω) dω over the sphere, by the midpoint rule on the map's own
  // (u, v) grid refined 8 times: the diffuse value at normal n for kd = 1.
  double irradiance(const glm::dvec3& n, double rotateDeg) const {
    const int nu = w * 8, nv = h * 8;
    const double rot = rotateDeg * M_PI / 180, c = std::cos(rot), s = std::sin(rot);
    double sum = 0;
    for (int j = 0; j < nv; ++j) {
      const double v = (j + 0.5) / nv, sinT = std::sin(M_PI * v);
      for (int i = 0; i < nu; ++i) {
        const double u = (i + 0.5) / nu;
        const glm::dvec3 d0 = mapDirection(u, v);  // the map's own direction
        const glm::dvec3 d(c * d0.x - s * d0.y, s * d0.x + c * d0.y, d0.z);  // after rotate
        const double cosN = glm::dot(n, d);
        if (cosN > 0) sum += bilinear(u, v) * cosN * sinT;
      }
    }
    return sum * (2 * M_PI / nu) * (M_PI / nv) / M_PI;
  }
};

}  // namespace

TEST(Claims, EnvironmentMapLayoutRotateAndIntensityGiveTheIntegralTheTestComputes) {
  // A sphere lit by a map with one bright lobe. At every hit, diffuse (kd = 1) must be the
  // cosine-weighted integral of the map as this test lays it out, rotates and scales it. A
  // map read half a turn round, mirrored, upside down, or rotated the other way lights the
  // other side of the sphere.
  test::TempDir dir;
  const LobeMap map;
  map.write(dir.file("lobe.exr"));
  auto render = [&](double rotate, double intensity, uint32_t seed) {
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(
        "strata: 1\nname: env\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
        "  sky: {type: Environment, path: lobe.exr, rotate: " +
            std::to_string(rotate) + ", intensity: " + std::to_string(intensity) +
            "}\n"
            "  cam: {type: Camera, width: 24, height: 24, azimuth: 30, elevation: 20, "
            "distance: 1.6}\n"
            "  surf: {type: Surfaces, iso: [0.5], kd: 1, ks: 0}\n"
            "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
            "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 256, "
            "specular_samples: 1, sampler: mis, random: independent}\n"
            "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
            "  out: {type: Output, image: comp, path: o.exr}\n",
        dir.path().string()));
    RunSettings rs;
    rs.seed = seed;
    rs.graphDir = rs.outputDir = dir.path().string();
    exec.run(rs);
    auto hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
    return std::pair{test::readBack(*exec.output("beauty", "diffuse")),
                     test::readTexture(*hit->normal)};
  };
  for (const auto& [rotate, intensity] :
       std::vector<std::pair<double, double>>{{0.0, 1.0}, {37.0, 1.0}, {-90.0, 2.5}}) {
    // Eight seeds: their spread gives each pixel's noise, so the bound follows the samples
    // (the z below is then Student's t with 7 degrees of freedom: |t| > 6 has odds 5e-4).
    const int K = 8;
    std::vector<test::Pixels> runs;
    test::Pixels normals;
    for (uint32_t seed = 1; seed <= uint32_t(K); ++seed) {
      auto [d, nrm] = render(rotate, intensity, seed);
      runs.push_back(d);
      normals = nrm;
    }
    int tested = 0, bad = 0, bright = 0;
    double worst = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        if (runs[0].at(x, y)[3] <= 0) continue;
        const float* nn = normals.at(x, y);
        const glm::dvec3 n = glm::normalize(glm::dvec3(nn[0], nn[1], nn[2]));
        const double expect = intensity * map.irradiance(n, rotate);
        double m = 0, q = 0;
        for (const auto& r : runs) m += r.at(x, y)[0] / K;
        for (const auto& r : runs) q += std::pow(r.at(x, y)[0] - m, 2) / (K - 1);
        // The standard error of the K-run mean from the runs' spread, floored at 0.2% for the
        // GL filter's 8-bit weights (llvmpipe), and the pixel's own normal in the integral.
        const double se = std::sqrt(q / K + std::pow(0.002 * expect, 2));
        const double z = (m - expect) / se;
        worst = std::max(worst, std::fabs(z));
        bad += std::fabs(z) > 6;
        bright += expect > 0.5 * intensity;
        ++tested;
      }
    std::cout << "environment rotate " << rotate << " intensity " << intensity << ": " << tested
              << " pixels, worst |z| " << worst << ", " << bright << " lit by the lobe\n";
    EXPECT_GT(tested, 150);
    EXPECT_GT(bright, 10) << "the lobe must light part of what the camera sees";
    EXPECT_LE(bad, tested / 100) << "rotate " << rotate;
  }
}

TEST(Claims, PngIsTheCompositeThroughExposureAndSrgb) {
  // Background pixels of a uniform sky hold its colour exactly; the PNG is sRGB(c · 2^exposure)
  // in 8 bits (both branches of the sRGB curve, and a clipped channel).
  auto srgb = [](double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
  };
  for (double exposure : {1.0, -1.0}) {
    test::TempDir dir;
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(
        "strata: 1\nname: png\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [16, 16, 16]}\n"
        "  sky: {type: Environment, kind: uniform, color: [0.001, 0.2, 0.7]}\n"
        "  cam: {type: Camera, width: 16, height: 16, distance: 1.6}\n"
        "  surf: {type: Surfaces, iso: [0.5]}\n"
        "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
        "  comp: {type: Composite, background: environment, environment: sky, camera: cam, "
        "layers: [hit.mask]}\n"
        "  out: {type: Output, image: comp, path: o.exr, png: o.png, exposure: " +
            std::to_string(exposure) + "}\n",
        dir.path().string()));
    RunSettings rs;
    rs.outputDir = dir.path().string();
    exec.run(rs);
    const io::Image png = io::readImage(dir.file("o.png"));
    const double scale = std::exp2(exposure);
    const double linear[3] = {0.001, 0.2, 0.7};
    for (int c = 0; c < 3; ++c) {
      const double expect = std::round(255 * srgb(linear[c] * scale)) / 255;
      EXPECT_NEAR(png.at(0, 0, c), expect, 1.01 / 255)
          << "channel " << c << " exposure " << exposure;
    }
    EXPECT_NEAR(png.at(0, 0, 3), 1.0, 1e-6);  // the background covers the pixel
  }
}

TEST(Claims, TwoLayersSharingAPortNameBothTakeNodeAndPort) {
  // Output's rule (nodes/output.cpp): where two links would share one layer name, both take
  // node_port. Two Scatter passes both offer "scatter".
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(
      "strata: 1\nname: names\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [16, 16, 16]}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  tf: {type: TransferFunction}\n"
      "  cam: {type: Camera, width: 8, height: 8, distance: 1.6}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.6]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  grey: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 1, "
      "secondary: 1}\n"
      "  white: {type: FastScatter, hit: hit, environment: sky, transfer: tf, primary: 1}\n"
      "  comp: {type: Composite, layers: [grey, white]}\n"
      "  out: {type: Output, image: comp, path: o.exr, layers: [grey, white]}\n",
      dir.path().string()));
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  const io::Image exr = io::readImage(dir.file("o.exr"));
  EXPECT_GE(exr.channelIndex("grey_scatter.R"), 0);
  EXPECT_GE(exr.channelIndex("white_scatter.R"), 0);
  EXPECT_EQ(exr.channelIndex("scatter.R"), -1);
}
