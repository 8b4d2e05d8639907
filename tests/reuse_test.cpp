// Temporal reuse across camera moves: which outputs reuse is declared once on the node and the
// executor follows the declaration alone; an orbit with reuse beats a reset at equal new
// samples; nothing is reused across a disocclusion; view-dependent outputs keep a bounded
// history; batch runs never reuse; a gain change still re-runs only the Composite.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>

#include "exec/executor.h"
#include "graph/graph_yaml.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

const OutputDecl& out(const std::string& type, const std::string& port) {
  return *builtinRegistry().find(type)->output(port);
}

// Renders `yaml` at azimuth `from` for `frames` frames, moves the camera to `to` and renders
// one more; returns the executor for reading back.
struct Orbit {
  test::TempDir dir;
  Executor exec{test::gpu(), builtinRegistry()};
  Graph g;
  RunSettings rs;
  Orbit(const std::string& yaml, double from, double to, int frames, bool reuse,
        void (*prepare)(const std::string& dir) = nullptr) {
    if (prepare) prepare(dir.path().string());
    g = test::graphFromText(yaml, dir.path().string());
    rs.graphDir = rs.outputDir = dir.path().string();
    rs.writeOutputs = false;
    rs.reuseAcrossViews = reuse;
    g.find("cam")->setParam("azimuth", from);
    exec.setGraph(g);
    for (int f = 0; f < frames; ++f) {
      rs.frame = f;
      exec.run(rs);
    }
    g.find("cam")->setParam("azimuth", to);
    exec.setGraph(g);
    rs.frame = frames;
    exec.run(rs);
  }
  test::Pixels image(const std::string& node, const std::string& port) {
    return test::readBack(*exec.output(node, port));
  }
  test::Pixels variance(const std::string& node, const std::string& port) {
    auto img = std::dynamic_pointer_cast<const ImageResource>(exec.output(node, port));
    return test::readTexture(*img->variance);
  }
};

std::string sphere(int diffuse, const std::string& extra = "", int size = 64) {
  return "strata: 1\nname: orbit\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  cam: {type: Camera, width: " +
         std::to_string(size) + ", height: " + std::to_string(size) +
         ", elevation: 20, distance: 1.6}\n"
         "  surf: {type: Surfaces, iso: [0.5], kd: 0.8, ks: 0.5, shininess: 20}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, sampler: importance, random: "
         "independent, diffuse_samples: " +
         std::to_string(diffuse) + ", specular_samples: 2" + extra +
         "}\n"
         "  comp: {type: Composite, layers: [beauty.diffuse, beauty.specular]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

double rmseOnHits(const test::Pixels& a, const test::Pixels& ref) {
  double e = 0;
  int n = 0;
  for (size_t i = 0; i < ref.rgba.size(); i += 4)
    if (ref.rgba[i + 3] > 0)
      for (int c = 0; c < 3; ++c) {
        e += (a.rgba[i + c] - ref.rgba[i + c]) * (a.rgba[i + c] - ref.rgba[i + c]);
        ++n;
      }
  return std::sqrt(e / n);
}

// A test node that records what the executor told it: it knows nothing of cameras.
struct ProbeLog {
  std::vector<std::pair<bool, int64_t>> runs;  // (viewMoved, accumulatedFrames)
};
ProbeLog& probeLog() {
  static ProbeLog log;
  return log;
}
class ProbeNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    probeLog().runs.push_back({ctx.viewMoved(), ctx.accumulatedFrames()});
    ctx.setOutput("value", std::make_shared<ImageResource>());
  }
};
NodeDecl probeDecl(const std::string& type, ViewReuse reuse) {
  NodeDecl d;
  d.type = type;
  d.stochastic = true;
  d.inputs = {{"camera", {PortType::Camera}, "", true, false, {}}};
  d.outputs = {{"value", PortType::Scalar, "", reuse}};
  d.create = [] { return std::make_unique<ProbeNode>(); };
  return d;
}

}  // namespace

TEST(Reuse, WhatReusesIsDeclaredOnTheNodes) {
  // View-independent layers reproject (AO with a bound it may lower); view-dependent ones
  // (specular, the scatter family's lobe about the refracted view) keep a bounded history, the
  // attenuation beside it starts over; the camera declares which of its parameters are its pose.
  EXPECT_EQ(out("IsoBeauty", "diffuse").reuse, ViewReuse::Reproject);
  EXPECT_EQ(out("IsoBeauty", "specular").reuse, ViewReuse::Bounded);
  EXPECT_EQ(builtinRegistry().find("IsoBeauty")->historyParam, "view_history");
  // AO's bound is all of its history unless a graph says less.
  EXPECT_EQ(out("AmbientOcclusion", "ao").reuse, ViewReuse::Bounded);
  EXPECT_EQ(builtinRegistry().find("AmbientOcclusion")->historyParam, "view_history");
  EXPECT_EQ(
      std::get<int64_t>(builtinRegistry().find("AmbientOcclusion")->param("view_history")->def),
      int64_t(1) << 20);
  for (const char* t : {"Scatter", "FastScatter", "Transmission"}) {
    const NodeDecl& d = *builtinRegistry().find(t);
    EXPECT_EQ(d.historyParam, "view_history") << t;
    EXPECT_EQ(d.outputs.at(0).reuse, ViewReuse::Bounded) << t;
    EXPECT_EQ(d.outputs.at(1).name, "attenuation") << t;
    EXPECT_EQ(d.outputs.at(1).reuse, ViewReuse::Reset) << t;
  }
  EXPECT_EQ(
      builtinRegistry().find("Camera")->viewParams,
      (std::vector<std::string>{"azimuth", "elevation", "distance", "fov", "target", "jitter"}));
  // Every other node reuses nothing.
  for (const auto& d : builtinRegistry().all()) {
    if (d.type == "IsoBeauty" || d.type == "AmbientOcclusion" || d.type == "Scatter" ||
        d.type == "FastScatter" || d.type == "Transmission")
      continue;
    for (const auto& o : d.outputs) EXPECT_EQ(o.reuse, ViewReuse::Reset) << d.type;
  }
}

TEST(Reuse, TheExecutorFollowsTheDeclarationAlone) {
  // Two node types the executor has never heard of, alike but for their declared reuse: after
  // a pose change, the one that declares Reproject is told the view moved and keeps its
  // frames; the one that declares Reset starts over; a size change is never a move.
  Registry reg;
  reg.add(nodes::cameraDecl());
  reg.add(probeDecl("Keeps", ViewReuse::Reproject));
  reg.add(probeDecl("Drops", ViewReuse::Reset));
  for (const char* type : {"Keeps", "Drops"}) {
    Diagnostics diags;
    Graph g = parseGraph(std::string("strata: 1\nname: p\nnodes:\n"
                                     "  cam: {type: Camera, width: 8, height: 8}\n"
                                     "  p: {type: ") +
                             type + ", camera: cam}\n",
                         "probe.yaml", reg, diags);
    ASSERT_TRUE(diags.ok()) << diags.str();
    Executor exec(test::gpu(), reg);
    CompileOptions opts;
    opts.requireOutput = false;
    opts.roots = {"p"};
    RunSettings rs;
    rs.reuseAcrossViews = true;
    probeLog().runs.clear();
    exec.setGraph(g, opts);
    for (int f = 0; f < 3; ++f) {
      rs.frame = f;
      exec.run(rs);
    }
    g.find("cam")->setParam("azimuth", 10.0);
    exec.setGraph(g, opts);
    exec.run(rs);
    g.find("cam")->setParam("width", int64_t(16));
    exec.setGraph(g, opts);
    exec.run(rs);
    const auto& runs = probeLog().runs;
    ASSERT_EQ(runs.size(), 5u);
    const bool keeps = std::string(type) == "Keeps";
    EXPECT_EQ(runs[2], std::make_pair(false, int64_t(2)));
    EXPECT_EQ(runs[3], keeps ? std::make_pair(true, int64_t(3)) : std::make_pair(false, int64_t(0)))
        << type;
    EXPECT_EQ(runs[4], std::make_pair(false, int64_t(0))) << type << ": a new size starts over";
  }
}

TEST(Reuse, AnOrbitWithReuseHasLowerErrorThanAResetAtEqualNewSamples) {
  // The sphere under a gradient sky, diffuse from 2 importance samples a frame: 8 frames at
  // azimuth 30°, then 3° further, one frame. With reuse the new view starts from ~8 frames of
  // history (error ≈ σ/3, plus what bilinear resampling blurs); a reset has one frame (σ).
  // Against 4096 samples at the new view (σ/45), reuse must at least halve the error.
  const int size = 64;
  Orbit reuse(sphere(2, "", size), 30, 33, 8, true);
  Orbit reset(sphere(2, "", size), 33, 33, 0, false);
  Orbit ref(sphere(4096, "", size), 33, 33, 0, false);
  const auto r = ref.image("beauty", "diffuse");
  const double withReuse = rmseOnHits(reuse.image("beauty", "diffuse"), r);
  const double withReset = rmseOnHits(reset.image("beauty", "diffuse"), r);
  std::cout << "orbit 3°: diffuse RMSE with reuse " << withReuse << ", reset " << withReset << "\n";
  EXPECT_LT(withReuse, 0.5 * withReset);
  // Most pixels carried their history: 8 frames blended, plus the new one.
  const auto v = reuse.variance("beauty", "diffuse");
  int carried = 0, hits = 0;
  for (size_t i = 0; i < v.rgba.size(); i += 4)
    if (r.rgba[i + 3] > 0) {
      ++hits;
      carried += v.rgba[i + 3] > 8.5f;
    }
  EXPECT_GT(carried, 0.8 * hits);
}

TEST(Reuse, ViewDependentLayersKeepABoundedHistoryAndBatchRunsNone) {
  for (int bound : {0, 2}) {
    Orbit o(sphere(2, ", view_history: " + std::to_string(bound)), 30, 33, 6, true);
    const auto v = o.variance("beauty", "specular");
    float most = 0;
    for (size_t i = 3; i < v.rgba.size(); i += 4) most = std::max(most, v.rgba[i]);
    EXPECT_LE(most, float(bound) + 1.0f + 1e-4f) << "view_history " << bound;
    EXPECT_GE(most, float(bound) + 1.0f - 1e-4f) << "view_history " << bound;
  }
  // A batch run (reuseAcrossViews off) starts every layer over after a move.
  Orbit batch(sphere(2), 30, 33, 6, false);
  for (const char* port : {"diffuse", "specular"}) {
    const auto v = batch.variance("beauty", port);
    for (size_t i = 3; i < v.rgba.size(); i += 4) ASSERT_EQ(v.rgba[i], 1.0f) << port;
  }
}

namespace {

// Two spheres of one surface (iso 0.5 of max(inside A, inside B)): a large one B at the back
// (centre y = −0.15, radius 0.25) and a small one A in front (y = +0.3, radius 0.1); the
// camera looks from +Y, so A hides a disc of B that an orbit uncovers.
const glm::dvec3 kCentreA(0, 0.3, 0), kCentreB(0, -0.15, 0);
const double kRadiusA = 0.1, kRadiusB = 0.25;

void writeOccluder(const std::string& dir) {
  const int n = 64;
  std::vector<unsigned char> v(size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::dvec3 p((x + 0.5) / n - 0.5, (y + 0.5) / n - 0.5, (z + 0.5) / n - 0.5);
        auto inside = [&](glm::dvec3 c, double r) {
          return std::clamp((r - glm::length(p - c)) / (2.0 / n) + 0.5, 0.0, 1.0);
        };
        const double f = std::max(inside(kCentreA, kRadiusA), inside(kCentreB, kRadiusB));
        v[(size_t(z) * n + y) * n + x] = static_cast<unsigned char>(std::lround(255 * f));
      }
  std::ofstream(dir + "/occ.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), v.size());
}

// Distance from point c to the segment a–b.
double segmentDistance(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 d = b - a;
  const double t = std::clamp(glm::dot(c - a, d) / glm::dot(d, d), 0.0, 1.0);
  return glm::length(a + t * d - c);
}

}  // namespace

TEST(Reuse, NothingIsReusedAcrossADisocclusion) {
  // 4 frames from azimuth 0, then 30° round: each pixel that now sees B where, by the scene's
  // own geometry, A hid that point from the old camera must start over (one frame of history);
  // each that saw it before keeps its frames. Both are classified analytically, with a margin
  // of 0.04 world units (2.5 voxels, 2 pixel footprints) so the boundary decides nothing.
  // "Saw it" means facing the old camera within 60°: there the old texels lie at most 2.2
  // footprints apart on the surface, so the nearest is within the reprojection's 1.5 of any
  // point (further round, the old view saw the surface too thinly to carry it).
  const std::string yaml =
      "strata: 1\nname: occ\nnodes:\n"
      "  vol: {type: Volume, path: occ.raw, dims: [64, 64, 64], voxel: uint8}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  cam: {type: Camera, width: 64, height: 64, elevation: 0, distance: 2.2, fov: 20}\n"
      "  surf: {type: Surfaces, units: normalized, iso: [0.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  ao: {type: AmbientOcclusion, hit: hit, rays: 2}\n"
      "  comp: {type: Composite, layers: [ao]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n";
  Orbit o(yaml, 0, 30, 4, true, writeOccluder);
  const auto pos = o.image("hit", "position");
  const auto v = o.variance("ao", "ao");
  const glm::dvec3 oldCam(0, 2.2, 0);  // azimuth 0, elevation 0, distance 2.2
  int uncovered = 0, seen = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float* p = pos.at(x, y);
      if (p[3] < 0) continue;
      const glm::dvec3 P(p[0], p[1], p[2]);
      if (std::abs(glm::length(P - kCentreB) - kRadiusB) > 0.02) continue;  // on B
      const double pass = segmentDistance(oldCam, P, kCentreA);
      const bool facedOld =
          glm::dot(glm::normalize(P - kCentreB), glm::normalize(oldCam - P)) > 0.5;
      const float frames = v.at(x, y)[3];
      if (pass < kRadiusA - 0.04) {
        ++uncovered;
        EXPECT_EQ(frames, 1.0f) << "pixel " << x << "," << y << " was hidden by A";
      } else if (pass > kRadiusA + 0.04 && facedOld) {
        ++seen;
        EXPECT_GT(frames, 4.5f) << "pixel " << x << "," << y << " was in view";
      }
    }
  EXPECT_GT(uncovered, 15) << "the orbit must uncover part of B";
  EXPECT_GT(seen, 200);
}

TEST(Reuse, AGainChangeStillReRunsOnlyTheComposite) {
  // Denoised layers in the stack: a gain is the Composite's alone (and the Output's, which
  // writes it), whatever Denoise does.
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  Graph g = test::graphFromText(
      "strata: 1\nname: gain\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  cam: {type: Camera, width: 16, height: 16, distance: 1.6}\n"
      "  surf: {type: Surfaces, iso: [0.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky}\n"
      "  ao: {type: AmbientOcclusion, hit: hit, rays: 4}\n"
      "  d1: {type: Denoise, layer: beauty.diffuse, hit: hit, albedo: hit.albedo}\n"
      "  d2: {type: Denoise, layer: ao, hit: hit}\n"
      "  comp: {type: Composite, layers: [d1, {input: d2, mode: multiply}]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n",
      dir.path().string());
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.setGraph(g);
  exec.run(rs);
  g.find("comp")->inputRef("layers").links[0].attrs.push_back({"gain", 0.5, {}});
  exec.setGraph(g);
  const RunReport r = exec.run(rs);
  std::vector<std::string> ran;
  for (const auto& n : r.nodes)
    if (n.executed) ran.push_back(n.id);
  EXPECT_EQ(ran, (std::vector<std::string>{"comp", "out"}));
  for (const char* id : {"beauty", "ao", "d1", "d2", "hit"})
    EXPECT_EQ(exec.executions(id), 1) << id;
}

namespace {

// The orbit camera's frame (nodes/camera.cpp's convention, restated): position and basis.
struct View {
  glm::dvec3 pos, forward, right, up;
  View(double azimuthDeg, double elevationDeg, double distance) {
    const double az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
    pos = distance *
          glm::dvec3(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    forward = glm::normalize(-pos);
    right = glm::normalize(glm::cross(forward, glm::dvec3(0, 0, 1)));
    up = glm::cross(right, forward);
  }
  // Continuous pixel coordinates of P (texel centres at integers) for a square image of `size`
  // with a 30° vertical field of view; z is the camera-space depth.
  glm::dvec2 project(glm::dvec3 P, int size, double& z) const {
    const glm::dvec3 d = P - pos;
    z = glm::dot(d, forward);
    const double t = std::tan(glm::radians(15.0));
    const glm::dvec2 s(glm::dot(d, right) / (z * t), glm::dot(d, up) / (z * t));
    return glm::dvec2((s.x + 1) * 0.5, (1 - s.y) * 0.5) * double(size) - 0.5;
  }
};

}  // namespace

TEST(Reuse, HistoryComesOnlyFromTexelsThatSawThePointItself) {
  // The sphere seen from azimuth 30° for 4 frames, then 36°. Each new hit is projected into
  // the old view by the test's own camera; of the four texels around it, those whose old hit
  // is within 1.5 pixel footprints of the new point (and on it: normal within 25°) saw it.
  // Where none did, by a margin, the pixel starts over; where one did, it keeps its frames.
  // At grazing views neighbouring texels see points far apart on the surface: a reprojection
  // that only asks for the tangent plane carries their light to the silhouette.
  const int size = 64;
  const double from = 30, to = 36, elevation = 20, distance = 1.6;
  Orbit old(sphere(2, "", size), from, from, 0, false);
  Orbit o(sphere(2, "", size), from, to, 4, true);
  const auto oldPos = old.image("hit", "position"), oldNormal = old.image("hit", "normal");
  const auto pos = o.image("hit", "position"), normal = o.image("hit", "normal");
  const auto v = o.variance("beauty", "diffuse");
  const View before(from, elevation, distance), after(to, elevation, distance);
  int farFromAll = 0, nearOne = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float* p = pos.at(x, y);
      if (p[3] < 0) continue;
      const glm::dvec3 P(p[0], p[1], p[2]);
      const glm::dvec3 n(normal.at(x, y)[0], normal.at(x, y)[1], normal.at(x, y)[2]);
      double z = 0;
      // The test's camera must put the new hit back on its own pixel.
      const glm::dvec2 self = after.project(P, size, z);
      ASSERT_NEAR(self.x, x, 1e-2);
      ASSERT_NEAR(self.y, y, 1e-2);
      const glm::dvec2 f = before.project(P, size, z);
      const double footprint = 2 * z * std::tan(glm::radians(15.0)) / size;
      const glm::ivec2 i0(int(std::floor(f.x)), int(std::floor(f.y)));
      // The nearest old texel on the same surface, in footprints: for "none saw it" among
      // texels whose normal is within 28° (the reprojection's 25° and a margin), for "one saw
      // it" within 23°.
      double nearestLoose = 1e9, nearest = 1e9;
      for (int k = 0; k < 4; ++k) {
        const glm::ivec2 q = i0 + glm::ivec2(k & 1, k >> 1);
        if (q.x < 0 || q.y < 0 || q.x >= size || q.y >= size) continue;
        const float* Q = oldPos.at(q.x, q.y);
        const float* m = oldNormal.at(q.x, q.y);
        if (Q[3] < 0) continue;
        const double cosine = glm::dot(n, glm::dvec3(m[0], m[1], m[2]));
        const double d = glm::length(glm::dvec3(Q[0], Q[1], Q[2]) - P) / footprint;
        if (cosine >= 0.88) nearestLoose = std::min(nearestLoose, d);
        if (cosine >= 0.92) nearest = std::min(nearest, d);
      }
      const float frames = v.at(x, y)[3];
      if (nearestLoose > 1.7 && nearestLoose < 1e8) {
        ++farFromAll;
        EXPECT_EQ(frames, 1.0f) << "pixel " << x << "," << y << ": the nearest old texel saw "
                                << nearestLoose << " footprints away";
      } else if (nearest < 1.3) {
        ++nearOne;
        EXPECT_GT(frames, 1.5f) << "pixel " << x << "," << y;
      }
    }
  std::cout << "new hits far from every old texel: " << farFromAll << ", near one: " << nearOne
            << "\n";
  EXPECT_GT(farFromAll, 10) << "the orbit must put grazing pixels between far-apart texels";
  EXPECT_GT(nearOne, 1000);
}
