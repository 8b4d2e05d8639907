// What a render says about the volume it read: the render report's lines and the EXR header's
// strata:<volume>.* attributes, and the warnings about sound data. Nothing is reoriented.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "io/image_io.h"
#include "support/test_support.h"
#include "support/volume_fixtures.h"

using namespace strata;

namespace {

std::string graphFor(const std::string& volume) {
  return "strata: 1\nname: r\nnodes:\n  vol: {type: Volume, " + volume +
         "}\n  sky: {type: Environment, kind: uniform}\n"
         "  cam: {type: Camera, width: 8, height: 8}\n"
         "  surf: {type: Surfaces, iso: [0], units: normalized}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 1, "
         "specular_samples: 1}\n"
         "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

}  // namespace

TEST(VolumeReport, OrientationAndDirectionGoIntoTheReportAndTheExrHeader) {
  test::TempDir dir;
  // An sform whose voxel axes point anterior, superior and right (RAS millimetres): ASR.
  test::Nifti n = test::Nifti::ramp();
  n.sformCode = 1;
  n.srow = {0, 0, 2, 0, 1, 0, 0, 0, 0, 1, 0, 0};
  test::Bytes b = n.bytes();
  b.resize(b.size() + 16, 0);  // and 16 bytes after the voxels
  test::writeBytes(dir.file("v.nii"), b);
  test::writeText(dir.file("g.yaml"), graphFor("path: v.nii"));
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("g.yaml") + " -o " + dir.file("out"), &out), 0)
      << out;
  EXPECT_NE(out.find("vol.orientation: ASR"), std::string::npos) << out;
  // ITK's LPS: the x axis increases toward anterior (−y), y toward superior, z toward right (−x).
  EXPECT_NE(out.find("vol.direction: 0 -1 0 0 0 1 -1 0 0"), std::string::npos) << out;
  EXPECT_NE(out.find("vol.format: NIfTI-1"), std::string::npos) << out;
  EXPECT_NE(out.find("warning: node 'vol': " + dir.file("v.nii") +
                     ": 16 bytes after the voxel data are ignored"),
            std::string::npos)
      << out;
  const io::Image img = io::readImage(dir.file("out/o.exr"));
  EXPECT_EQ(img.attributes.at("strata:vol.orientation"), "ASR");
  EXPECT_EQ(img.attributes.at("strata:vol.direction"), "0 -1 0 0 0 1 -1 0 0");
  EXPECT_EQ(img.attributes.at("strata:vol.dims"), "4 3 2");
}

TEST(VolumeReport, DicomRescaleAndSeriesAreReported) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "ct");
  for (int z = 0; z < 3; ++z) {
    test::DicomSlice s;
    s.instance = z + 1;
    s.position = {0, 0, 1.5 * z};
    s.slope = 1;
    s.intercept = -1024;
    s.pixels.assign(size_t(s.rows) * s.cols, int16_t(1000 + 100 * z));
    test::writeBytes(dir.file("ct/IM" + std::to_string(z)), s.bytes());
  }
  test::writeText(dir.file("g.yaml"), graphFor("path: ct"));
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("g.yaml") + " -o " + dir.file("out"), &out), 0)
      << out;
  EXPECT_NE(out.find("vol.format: DICOM"), std::string::npos) << out;
  EXPECT_NE(out.find("vol.rescale: slope 1, intercept -1024"), std::string::npos) << out;
  EXPECT_NE(out.find("vol.series: 1.2.826.0.1.3680043.2.1125.1.1 (number 1, 'axial')"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("vol.spacing: 0.75 0.5 1.5"), std::string::npos) << out;
  // validate reads it too, and says nothing is wrong.
  EXPECT_EQ(test::runStrata("validate " + dir.file("g.yaml"), &out), 0) << out;
}

namespace {

// A float32 NIfTI of dims d (1 mm voxels) holding v.
test::Bytes floatNifti(std::array<int16_t, 3> d, const std::vector<float>& v) {
  test::Nifti n = test::Nifti::ramp();
  n.dim = {d[0], d[1], d[2], 1, 1, 1, 1};
  n.pixdim = {1, 1, 1};
  n.datatype = 16;
  n.bitpix = 32;
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  n.data.assign(b, b + v.size() * sizeof(float));
  return n.bytes();
}

std::string thin(const std::string& file, int n, char axis) {
  return "warning: node 'vol': " + file + ": is " + std::to_string(n) +
         (n == 1 ? " voxel" : " voxels") + " thin along " + axis +
         ": its gradients (central differences) along that axis are one-sided or zero, so "
         "normals there are unreliable";
}

}  // namespace

// NaN voxels among finite ones read as the window's low end: the volume renders, its range from
// the finite voxels. (One with no finite voxel at all fails: bad_input_test.cpp.)
TEST(VolumeReport, SomeNanVoxelsStillRender) {
  test::TempDir dir;
  std::vector<float> v(4 * 3 * 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i);
  v[7] = NAN;
  test::writeBytes(dir.file("v.nii"), floatNifti({4, 3, 3}, v));
  test::writeText(dir.file("g.yaml"), graphFor("path: v.nii"));
  std::string out;
  ASSERT_EQ(test::runStrata("render " + dir.file("g.yaml") + " -o " + dir.file("out"), &out), 0)
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/o.exr"))) << out;
  // 3 voxels along every axis: enough for central differences, so no warning of any kind.
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
}

// Fewer than 3 voxels along an axis: sound data that renders, but its normals along that axis
// cannot be trusted, and the render says so — in every format, and after a resample too.
TEST(VolumeReport, ThinVolumesWarn) {
  test::TempDir dir;
  std::vector<float> slice(4 * 3);
  for (size_t i = 0; i < slice.size(); ++i) slice[i] = float(i);
  test::writeBytes(dir.file("one.nii"), floatNifti({4, 3, 1}, slice));
  test::Bytes raw(reinterpret_cast<unsigned char*>(slice.data()),
                  reinterpret_cast<unsigned char*>(slice.data() + slice.size()));
  test::writeBytes(dir.file("one.raw"), raw);
  const std::string h =
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 1\nendian: little\nencoding: raw\n\n";
  test::Bytes nrrd(h.begin(), h.end());
  nrrd.insert(nrrd.end(), raw.begin(), raw.end());
  test::writeBytes(dir.file("one.nrrd"), nrrd);
  test::writeBytes(dir.file("two.nii"), test::Nifti::ramp().bytes());  // 4x3x2
  const struct {
    std::string volume, file;
    int n;
  } cases[] = {
      {"path: one.nii", "one.nii", 1},
      {"path: one.raw, dims: [4, 3, 1], voxel: float32", "one.raw", 1},
      {"path: one.nrrd", "one.nrrd", 1},
      {"path: two.nii", "two.nii", 2},
      {"procedural: sphere, dims: [8, 8, 8], resample: [8, 8, 2]", "", 2},
  };
  for (const auto& c : cases) {
    test::writeText(dir.file("g.yaml"), graphFor(c.volume));
    std::string out;
    ASSERT_EQ(test::runStrata("render " + dir.file("g.yaml") + " -o " + dir.file("out"), &out), 0)
        << c.volume << "\n"
        << out;
    const std::string source = c.file.empty() ? "procedural sphere" : dir.file(c.file);
    EXPECT_NE(out.find(thin(source, c.n, 'z')), std::string::npos) << c.volume << "\n" << out;
    // x (4 or 8 voxels) and y (3 or 8) are thick enough.
    EXPECT_EQ(out.find("thin along x"), std::string::npos) << out;
    EXPECT_EQ(out.find("thin along y"), std::string::npos) << out;
  }
}
