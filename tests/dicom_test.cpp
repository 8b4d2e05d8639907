// DICOM series through ITK's GDCM IO, on series the tests write slice by slice (explicit VR
// little endian, by volume_fixtures.cpp from the standard's element list, not through GDCM).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "base/error.h"
#include "exec/executor.h"
#include "io/volume_headers.h"
#include "io/volume_io.h"
#include "nodes.h"
#include "support/test_support.h"
#include "support/volume_fixtures.h"

using namespace strata;
using namespace strata::io;
using test::DicomSlice;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

VolumeReadOptions withSeries(const std::string& s = "") {
  VolumeReadOptions o;
  o.maxDim = 2048;
  o.series = s;
  return o;
}

// The stored value of voxel (x, y) on slice z: distinct everywhere, so a stride or order bug
// shows.
int16_t stored(int x, int y, int z) {
  return int16_t(100 * z + 10 * y + x - 200);
}

struct Series {
  DicomSlice proto;
  int slices = 4;
  double dz = 2.5;
  std::string prefix = "IM";

  // Writes the slices in shuffled order under names that do not sort by position; returns the
  // file names in position order.
  std::vector<std::string> write(const test::TempDir& d, const std::string& sub = "") const {
    std::filesystem::create_directories(d.path() / sub);
    std::vector<int> order(slices);
    for (int i = 0; i < slices; ++i) order[i] = i;
    std::mt19937 rng(7);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::string> names(slices);
    for (int k = 0; k < slices; ++k) {
      const int z = order[k];
      DicomSlice s = proto;
      s.instance = z + 1;
      // Position along the normal of the orientation (here: row × column).
      const glm::dvec3 r(s.orientation[0], s.orientation[1], s.orientation[2]);
      const glm::dvec3 c(s.orientation[3], s.orientation[4], s.orientation[5]);
      const glm::dvec3 n = glm::cross(r, c);
      for (int i = 0; i < 3; ++i) s.position[i] = proto.position[i] + n[i] * dz * z;
      s.pixels.clear();
      for (int y = 0; y < s.rows; ++y)
        for (int x = 0; x < s.cols; ++x) s.pixels.push_back(stored(x, y, z));
      names[z] = (std::filesystem::path(sub) / (prefix + std::to_string(1000 - 7 * k))).string();
      test::writeBytes(d.file(names[z]), s.bytes());
    }
    return names;
  }
};

}  // namespace

TEST(Dicom, SeriesIsSortedByPositionRescaledAndSpaced) {
  test::TempDir dir;
  Series s;
  s.proto.slope = 2;
  s.proto.intercept = -1024;
  s.write(dir, "ct");
  const VolumeData v = readVolumeFile(dir.file("ct"), withSeries());
  ASSERT_EQ(v.dims, glm::ivec3(5, 6, 4));
  // Pixel Spacing is (row spacing, column spacing): x steps along a row, by the column spacing.
  EXPECT_NEAR(v.spacing.x, 0.75, 1e-9);
  EXPECT_NEAR(v.spacing.y, 0.5, 1e-9);
  EXPECT_NEAR(v.spacing.z, 2.5, 1e-9);
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 5; ++x)
        ASSERT_EQ(v.voxels[(size_t(z) * 6 + y) * 5 + x], 2.0f * stored(x, y, z) - 1024.0f)
            << x << " " << y << " " << z;
  EXPECT_EQ(v.slope, 2.0);
  EXPECT_EQ(v.intercept, -1024.0);
  EXPECT_EQ(orientationCode(v), "LPS");  // identity orientation in DICOM's patient space
  EXPECT_EQ(v.format, "DICOM");
  EXPECT_NE(v.series.find("1.2.826.0.1.3680043.2.1125.1.1 (number 1, 'axial')"), std::string::npos)
      << v.series;
}

TEST(Dicom, OneFileWithoutExtensionReadsItsSeries) {
  test::TempDir dir;
  Series s;
  const auto names = s.write(dir, "ct");
  const VolumeData v = readVolumeFile(dir.file(names[2]), withSeries());
  EXPECT_EQ(v.dims, glm::ivec3(5, 6, 4));
  EXPECT_EQ(v.voxels[0], float(stored(0, 0, 0)));
}

TEST(Dicom, ObliqueOrientationGoesIntoTheDirection) {
  test::TempDir dir;
  Series s;
  // Coronal: rows run left → right (+x), columns head → feet (−z); slices step posterior (+y)?
  // The normal is row × column = (1,0,0) × (0,0,−1) = (0,1,0).
  s.proto.orientation = {1, 0, 0, 0, 0, -1};
  s.write(dir, "cor");
  const VolumeData v = readVolumeFile(dir.file("cor"), withSeries());
  EXPECT_EQ(orientationCode(v), "LIP");
  EXPECT_EQ(directionText(v), "1 0 0 0 0 -1 0 1 0");
}

TEST(Dicom, SeveralSeriesAreListedAndPickedBySeries) {
  test::TempDir dir;
  Series a, b;
  b.proto.seriesUid = "1.2.826.0.1.3680043.2.1125.1.2";
  b.proto.seriesNumber = 7;
  b.proto.description = "coronal recon";
  b.proto.rows = 3;
  b.prefix = "B";
  a.write(dir, "two");
  b.write(dir, "two");
  const std::string e = errorOf([&] { readVolumeFile(dir.file("two"), withSeries()); });
  EXPECT_NE(e.find(dir.file("two") + ": holds 2 DICOM series; pick one with 'series:'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("1.2.826.0.1.3680043.2.1125.1.1 (number 1, 'axial'), 4 files"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("1.2.826.0.1.3680043.2.1125.1.2 (number 7, 'coronal recon'), 4 files"),
            std::string::npos)
      << e;
  EXPECT_EQ(readVolumeFile(dir.file("two"), withSeries("7")).dims.y, 3);
  EXPECT_EQ(readVolumeFile(dir.file("two"), withSeries("Coronal Recon")).dims.y, 3);
  EXPECT_EQ(readVolumeFile(dir.file("two"), withSeries("1.2.826.0.1.3680043.2.1125.1.1")).dims.y,
            6);
  EXPECT_NE(errorOf([&] {
              readVolumeFile(dir.file("two"), withSeries("9"));
            }).find("no DICOM series '9' (by UID, number or description)"),
            std::string::npos);
}

TEST(Dicom, BrokenSeriesAreClearErrors) {
  struct Case {
    std::string name;
    std::function<void(const test::TempDir&)> make;
    std::string expect;
  };
  std::vector<Case> cases;
  cases.push_back({"missing slice",
                   [](auto& d) {
                     Series s;
                     s.slices = 5;
                     const auto names = s.write(d, "v");
                     std::filesystem::remove(d.file(names[2]));
                   },
                   "missing slice: 1 between"});
  cases.push_back({"varying spacing",
                   [](auto& d) {
                     Series s;
                     const auto names = s.write(d, "v");
                     DicomSlice extra = s.proto;
                     extra.instance = 9;
                     extra.position = {0, 0, 7.5 + 1.2};  // 1.2 mm after the last, not 2.5
                     extra.pixels.assign(30, 0);
                     test::writeBytes(d.file("v/extra"), extra.bytes());
                   },
                   "slice spacing varies: 1.2 mm between"});
  cases.push_back({"duplicate position",
                   [](auto& d) {
                     Series s;
                     s.write(d, "v");
                     DicomSlice dup = s.proto;
                     dup.instance = 9;
                     dup.pixels.assign(30, 0);
                     test::writeBytes(d.file("v/dup"), dup.bytes());
                   },
                   "two slices at the same position"});
  cases.push_back({"mixed sizes",
                   [](auto& d) {
                     Series s;
                     s.write(d, "v");
                     DicomSlice odd = s.proto;
                     odd.instance = 9;
                     odd.rows = 4;
                     odd.position = {0, 0, 10};
                     odd.pixels.assign(20, 0);
                     test::writeBytes(d.file("v/odd"), odd.bytes());
                   },
                   "slices of different sizes"});
  cases.push_back({"undecodable transfer syntax",
                   [](auto& d) {
                     Series s;
                     s.slices = 2;
                     s.proto.transferSyntax =
                         "1.2.840.10008.1.2.4.110";  // JPEG XL: GDCM 3.0 has none
                     s.write(d, "v");
                   },
                   "JPEG XL lossless (1.2.840.10008.1.2.4.110)"});
  cases.push_back({"multi-frame among slices",
                   [](auto& d) {
                     Series s;
                     s.write(d, "v");
                     DicomSlice mf = s.proto;
                     mf.instance = 9;
                     mf.frames = 3;
                     mf.position = {0, 0, 10};
                     mf.pixels.assign(90, 0);
                     test::writeBytes(d.file("v/mf"), mf.bytes());
                   },
                   "a multi-frame file (3 frames) in a series of 5 files"});
  cases.push_back({"empty folder",
                   [](auto& d) { std::filesystem::create_directories(d.path() / "v"); },
                   "no DICOM series in this folder"});
  for (const auto& c : cases) {
    test::TempDir dir;
    c.make(dir);
    const std::string e = errorOf([&] { readVolumeFile(dir.file("v"), withSeries()); });
    EXPECT_NE(e.find(dir.file("v")), std::string::npos) << c.name << ": names no file: " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos)
        << c.name << ": '" << c.expect << "' not in: " << e;
  }
}

TEST(Dicom, SliceSpacingRule) {
  const std::vector<std::string> n{"a", "b", "c", "d", "e"};
  EXPECT_DOUBLE_EQ(checkSliceSpacing("f", {0, 2, 4, 6}, n), 2.0);
  // Within 1%: rounding in the headers is not an error.
  EXPECT_NEAR(checkSliceSpacing("f", {0, 2, 4.015, 6}, n), 2.0, 0.02);
  EXPECT_NE(errorOf([&] {
              checkSliceSpacing("f", {0, 2, 4, 8, 10}, n);
            }).find("missing slice: 1"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              checkSliceSpacing("f", {0, 2, 4, 10, 12}, n);
            }).find("missing slices: 2"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              checkSliceSpacing("f", {0, 2, 4, 4.1, 6}, n);
            }).find("varies"),
            std::string::npos);
  // A gap of 10^230 slices is not slices missing, and must not overflow counting them
  // (fuzz_volume_header; tests/fuzz/regressions/volume_header/slice-gap-1e230-medians).
  EXPECT_NE(errorOf([&] {
              checkSliceSpacing("f", {0, 1, 2, 1e230}, n);
            }).find("varies"),
            std::string::npos);
}

TEST(Dicom, SameVolumeAsDicomAndRawGivesTheSameDepthLayer) {
  // A sphere of stored values written once as a DICOM series and once as raw int16.
  test::TempDir dir;
  const int n = 24;
  std::filesystem::create_directories(dir.path() / "sphere");
  std::vector<unsigned char> raw;
  for (int z = 0; z < n; ++z) {
    DicomSlice s;
    s.rows = s.cols = n;
    s.pixelSpacing = {1, 1};
    s.instance = z + 1;
    s.position = {0, 0, double(z)};
    s.slope = 1;
    s.intercept = -1000;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = glm::length(glm::dvec3(x, y, z) + 0.5 - n / 2.0) / (n / 2.0);
        const int16_t v = int16_t(std::lround(2000 * std::max(0.0, 1 - r)));
        s.pixels.push_back(v);
        const int16_t hu = int16_t(v - 1000);  // the rescale, applied by hand for the raw file
        raw.push_back(uint8_t(hu & 0xff));
        raw.push_back(uint8_t((uint16_t(hu) >> 8) & 0xff));
      }
    test::writeBytes(dir.file("sphere/s" + std::to_string(z)), s.bytes());
  }
  test::writeBytes(dir.file("sphere.raw"), raw);
  auto depth = [&](const std::string& volume) {
    const Graph g = test::graphFromText(
        "strata: 1\nname: d\nnodes:\n  vol: {type: Volume, " + volume +
            "}\n  cam: {type: Camera, width: 32, height: 32, azimuth: 30, elevation: 20}\n"
            "  surf: {type: Surfaces, iso: [-200]}\n"
            "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n",
        dir.path().string());
    Executor ex(test::gpu(), builtinRegistry());
    CompileOptions co;
    co.roots = {"hit"};
    co.requireOutput = false;
    ex.setGraph(g, co);
    RunSettings rs;
    rs.graphDir = dir.path().string();
    ex.run(rs);
    return test::readBack(*ex.output("hit", "depth"));
  };
  const test::Pixels a = depth("path: sphere");
  const test::Pixels b = depth("path: sphere.raw, dims: [24, 24, 24], voxel: int16");
  int hits = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    ASSERT_EQ(a.rgba[i], b.rgba[i]) << "pixel value " << i;
    hits += i % 4 == 0 && a.rgba[i] < 1e9f;  // 1e10 where nothing was hit
  }
  EXPECT_GT(hits, 100);  // the sphere is in view: the comparison is not of two empty images
}

TEST(Dicom, OneMultiFrameFileIsAVolume) {
  test::TempDir dir;
  DicomSlice mf;
  mf.frames = 3;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < mf.rows; ++y)
      for (int x = 0; x < mf.cols; ++x) mf.pixels.push_back(stored(x, y, z));
  std::filesystem::create_directories(dir.path() / "mf");
  test::writeBytes(dir.file("mf/frames.dcm"), mf.bytes());
  const VolumeData v = readVolumeFile(dir.file("mf/frames.dcm"), withSeries());
  ASSERT_EQ(v.dims, glm::ivec3(5, 6, 3));
  EXPECT_EQ(v.voxels[(2 * 6 + 1) * 5 + 3], float(stored(3, 1, 2)));
}
