// Bad input, as a user would produce it: a clear error naming the file and the problem, a
// non-zero exit, no crash, and no output file.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/image_io.h"
#include "support/test_support.h"
#include "support/volume_fixtures.h"

using namespace strata;

namespace {

// A working graph around one Volume node; `volume` replaces its parameters.
std::string withVolume(const std::string& volume, const std::string& env = "kind: uniform") {
  return "strata: 1\nname: bad\nnodes:\n"
         "  vol: {type: Volume, " +
         volume +
         "}\n"
         "  sky: {type: Environment, " +
         env +
         "}\n"
         "  cam: {type: Camera, width: 16, height: 16}\n"
         "  surf: {type: Surfaces, iso: [0.5]}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 1, "
         "specular_samples: 1}\n"
         "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
         "  out: {type: Output, image: comp, path: o.exr, png: o.png}\n";
}

struct Case {
  std::string name;
  std::string graph;                                  // graph text
  std::function<void(const test::TempDir&)> prepare;  // fixture files
  std::vector<std::string> expect;                    // substrings of the error
  std::string outDir = "out";
  bool validate = false;  // `strata validate` must say the same (it reads what render reads)
  std::string env = "";   // environment for both ("STRATA_MEMORY_BUDGET_MB=1")
};

test::Bytes bytesOf(const std::vector<float>& v) {
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  return test::Bytes(b, b + v.size() * sizeof(float));
}

// The NIfTI's voxels become float32 ones holding v (native byte order: little endian here).
void float32(test::Nifti& n, const std::vector<float>& v) {
  n.datatype = 16;
  n.bitpix = 32;
  n.data = bytesOf(v);
}

void writeBytes(const std::string& path, size_t n) {
  std::ofstream(path, std::ios::binary) << std::string(n, '\x05');
}

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"malformed_yaml",
               "strata: 1\nnodes:\n  a: {type: Camera\n",
               nullptr,
               {"g.yaml:", "malformed YAML"}});
  c.push_back({"unknown_type",
               withVolume("procedural: sphere") + "  x: {type: IsoBeuty}\n",
               nullptr,
               {"g.yaml:12:", "node 'x'", "did you mean 'IsoBeauty'"}});
  c.push_back({"unknown_param",
               withVolume("procedural: sphere, dimz: [4, 4, 4]"),
               nullptr,
               {"g.yaml:4:", "node 'vol'", "no parameter or input 'dimz'", "did you mean 'dims'"}});
  std::string port = withVolume("procedural: sphere");
  port.replace(port.find("beauty.diffuse"), 14, "beauty.difuse");
  c.push_back({"unknown_port",
               port,
               nullptr,
               {"node 'comp'", "no output 'difuse'", "did you mean 'diffuse'"}});
  std::string wrongType = withVolume("procedural: sphere");
  wrongType.replace(wrongType.find("volume: vol"), 11, "volume: cam");
  c.push_back({"wrong_port_type",
               wrongType,
               nullptr,
               {"node 'hit'", "expects Volume, but 'cam' is Camera"}});
  std::string cycle = withVolume("procedural: sphere");
  cycle.replace(cycle.find("layers: [beauty.diffuse]"), 24, "layers: [beauty.diffuse, comp2]");
  cycle += "  comp2: {type: Composite, layers: [comp]}\n";
  c.push_back({"cycle", cycle, nullptr, {"cycle: comp -> comp2 -> comp"}});
  c.push_back({"missing_volume",
               withVolume("path: nowhere.nii.gz"),
               nullptr,
               {"nowhere.nii.gz", "not found"}});
  c.back().validate = true;
  c.push_back({"missing_environment",
               withVolume("procedural: sphere", "path: nowhere.exr"),
               nullptr,
               {"nowhere.exr", "not found"}});
  c.back().validate = true;
  c.push_back({"truncated_raw",
               withVolume("path: v.raw, dims: [8, 8, 8], voxel: uint16"),
               [](const test::TempDir& d) { writeBytes(d.file("v.raw"), 1000); },
               {"v.raw", "file has 1000 bytes", "needs 1024", "truncated"}});
  c.back().validate = true;
  c.push_back({"truncated_gzip",
               withVolume("path: v.raw.gz, dims: [8, 8, 8]"),
               [](const test::TempDir& d) {
                 gzFile gz = gzopen(d.file("v.raw.gz").c_str(), "wb");
                 std::string data(300, 'x');
                 gzwrite(gz, data.data(), unsigned(data.size()));
                 gzclose(gz);
               },
               {"v.raw.gz", "truncated"}});
  c.back().validate = true;
  c.push_back({"header_dims_mismatch",
               withVolume("path: v.nhdr"),
               [](const test::TempDir& d) {
                 test::writeText(d.file("v.nhdr"),
                                 "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: "
                                 "raw\ndata file: v.bin\n");
                 writeBytes(d.file("v.bin"), 100);
               },
               {"v.nhdr", "holds 100 bytes of voxel data in the file", "needs 512"}});
  c.back().validate = true;
  c.push_back({"dims_overflow",
               withVolume("path: v.raw, dims: [4000000000, 4000000000, 4000000000]"),
               [](const test::TempDir& d) { writeBytes(d.file("v.raw"), 10); },
               {"node 'vol'", "dims", "exceed"}});
  c.push_back({"dims_over_gl_limit",
               withVolume("path: v.raw, dims: [100000, 2, 2]"),
               [](const test::TempDir& d) { writeBytes(d.file("v.raw"), 10); },
               {"v.raw", "largest 3D texture"}});
  c.push_back({"unsupported_voxel_type",
               withVolume("path: v.raw, dims: [2, 2, 2], voxel: complex64"),
               nullptr,
               {"node 'vol'", "no choice 'complex64'", "uint8"}});
  c.push_back(
      {"unsupported_voxel_type_in_header",
       withVolume("path: v.nhdr"),
       [](const test::TempDir& d) {
         test::writeText(
             d.file("v.nhdr"),
             "NRRD0004\ntype: int64\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nendian: little\n"
             "data file: v.bin\n");
         writeBytes(d.file("v.bin"), 64);
       },
       {"v.nhdr", "unsupported voxel type"}});
  c.back().validate = true;
  // The strict readers (one case per bullet of the issue; the rest in volume_strict_test.cpp).
  auto nifti = [&](const std::string& name, const std::function<void(test::Nifti&)>& f,
                   std::vector<std::string> expect, const std::string& file = "v.nii") {
    c.push_back({name, withVolume("path: " + file),
                 [f, file](const test::TempDir& d) {
                   test::Nifti n = test::Nifti::ramp();
                   f(n);
                   test::Bytes b = n.bytes();
                   if (file.ends_with(".gz")) b = test::gzipBytes(b);
                   test::writeBytes(d.file(file), b);
                 },
                 expect});
    c.back().validate = true;
    c.back().expect.insert(c.back().expect.begin(), file);
  };
  nifti("nifti_data_short", [](test::Nifti& n) { n.data.resize(30); },
        {"holds 30 bytes of voxel data after vox_offset 352", "needs 48 (cut off?)"});
  c.push_back({"nifti_gz_cut_short",
               withVolume("path: v.nii.gz"),
               [](const test::TempDir& d) {
                 test::Bytes gz = test::gzipBytes(test::Nifti::ramp().bytes());
                 gz.resize(gz.size() - 5);
                 test::writeBytes(d.file("v.nii.gz"), gz);
               },
               {"v.nii.gz", "gzip stream is cut short"}});
  c.back().validate = true;
  nifti("nifti_dim_zero", [](test::Nifti& n) { n.dim[0] = 0; }, {"dim[1] is 0"});
  nifti("nifti_dim_negative", [](test::Nifti& n) { n.dim[1] = -3; }, {"dim[2] is -3"});
  nifti("nifti_vox_offset_beyond_end", [](test::Nifti& n) { n.voxOffset = 4096; },
        {"vox_offset 4096 is beyond the end of the file"});
  nifti("nifti_bitpix_disagrees", [](test::Nifti& n) { n.bitpix = 32; },
        {"bitpix is 32, but datatype 4 (int16) has 16 bits"});
  nifti("nifti_no_magic", [](test::Nifti& n) { n.magic = "    "; }, {"has no NIfTI magic"});
  // No finite value at all: no data range, nothing to draw (an empty image with exit 0 before).
  nifti("nifti_all_nan", [](test::Nifti& n) { float32(n, std::vector<float>(24, NAN)); },
        {"v.nii: has no finite voxel value (every voxel is NaN or ±Inf)"});
  nifti("nifti_all_inf",
        [](test::Nifti& n) {
          std::vector<float> v(24, INFINITY);
          for (size_t i = 0; i < v.size(); i += 2) v[i] = -INFINITY;
          v[5] = NAN;
          float32(n, v);
        },
        {"v.nii: has no finite voxel value (every voxel is NaN or ±Inf)"});
  // Half the voxels finite (a checkerboard of NaN) reads; halving it by trilinear resampling
  // gives every new voxel a NaN neighbour. (validate does not resample.)
  c.push_back({"raw_no_finite_voxel_after_resample",
               withVolume("path: v.raw, dims: [8, 8, 8], voxel: float32, resample: [4, 4, 4]"),
               [](const test::TempDir& d) {
                 std::vector<float> v(512);
                 for (int i = 0; i < 512; ++i) v[i] = (i % 8 + i / 8 % 8 + i / 64) % 2 ? NAN : 1.0f;
                 test::writeBytes(d.file("v.raw"), bytesOf(v));
               },
               {"v.raw: has no finite voxel value after resampling to [4, 4, 4] (every voxel is "
                "NaN or ±Inf)"}});
  c.push_back({"mha_data_short",
               withVolume("path: v.mha"),
               [](const test::TempDir& d) {
                 test::writeText(d.file("v.mha"),
                                 "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = "
                                 "MET_USHORT\nElementDataFile = LOCAL\n" +
                                     std::string(700, 'x'));
               },
               {"v.mha", "holds 700 bytes of voxel data after its header",
                "8x8x8 uint16 needs 1024 (cut off?)"}});
  c.back().validate = true;
  c.push_back({"mha_2d",
               withVolume("path: v.mha"),
               [](const test::TempDir& d) {
                 test::writeText(d.file("v.mha"),
                                 "ObjectType = Image\nNDims = 2\nDimSize = 8 8\nElementType = "
                                 "MET_UCHAR\nElementDataFile = LOCAL\n" +
                                     std::string(64, 'x'));
               },
               {"v.mha: a 2-dimensional MetaImage is an image, not a volume (NDims = 2); strata "
                "reads 3D volumes"}});
  c.back().validate = true;
  // Limits before allocation: the GL's and the memory budget's.
  c.push_back({"environment_wider_than_gl",
               withVolume("procedural: sphere", "path: wide.exr"),
               [](const test::TempDir& d) {
                 io::Image img;
                 img.width = 16385;  // llvmpipe's 2D limit is 16384
                 img.height = 1;
                 img.channels = {"R", "G", "B"};
                 img.pixels.assign(size_t(img.width) * 3, 1.0f);
                 io::writeImage(d.file("wide.exr"), img);
               },
               {"wide.exr", "16385x1 is larger than the largest 2D texture this GL supports"}});
  c.push_back({"environment_over_memory_budget",
               withVolume("procedural: sphere, dims: [8, 8, 8]", "path: sky.exr"),
               [](const test::TempDir& d) {
                 io::Image img;
                 img.width = 512;
                 img.height = 256;
                 img.channels = {"R", "G", "B"};
                 img.pixels.assign(size_t(img.width) * img.height * 3, 1.0f);
                 io::writeImage(d.file("sky.exr"), img);
               },
               {"sky.exr", "a 512x256 image with 3 channels needs 4 MiB",
                "more than the memory budget of 1 MiB"}});
  c.back().validate = true;
  c.back().env = "STRATA_MEMORY_BUDGET_MB=1";
  c.push_back({"volume_over_memory_budget",
               withVolume("path: v.raw, dims: [128, 128, 64]"),
               [](const test::TempDir& d) { writeBytes(d.file("v.raw"), 128 * 128 * 64); },
               {"v.raw", "reading 1048576 voxels needs 5 MiB", "memory budget of 1 MiB"}});
  c.back().validate = true;
  c.back().env = "STRATA_MEMORY_BUDGET_MB=1";
  c.push_back(
      {"resample_over_memory_budget",
       withVolume("procedural: sphere, dims: [8, 8, 8], resample: [256, 256, 256]"),
       nullptr,
       {"node 'vol'", "resampling to [256, 256, 256] needs 65 MiB", "memory budget of 16 MiB"}});
  c.back().validate = true;
  c.back().env = "STRATA_MEMORY_BUDGET_MB=16";
  c.push_back({"resample_over_gl_limit",
               withVolume("procedural: sphere, dims: [8, 8, 8], resample: [4096, 2, 2]"),
               nullptr,
               {"(resampled)", "largest 3D texture (2048 per axis)"}});
  std::string bigImage = withVolume("procedural: sphere, dims: [8, 8, 8]");
  bigImage.replace(bigImage.find("width: 16, height: 16"), 21, "width: 1024, height: 1024");
  c.push_back({"image_over_memory_budget",
               bigImage,
               nullptr,
               {"1024x1024 RGBA32F needs 16 MiB", "memory budget of 8 MiB"}});
  c.back().env = "STRATA_MEMORY_BUDGET_MB=8";
  std::string iso = withVolume("procedural: sphere");
  iso.replace(iso.find("iso: [0.5]"), 10, "iso: [5]");
  c.push_back({"isovalue_outside_data_range",
               iso,
               nullptr,
               {"node 'hit'", "isovalue 5", "outside the data range"}});
  Case unwritable{"unwritable_output_dir",
                  withVolume("procedural: sphere"),
                  [](const test::TempDir& d) { test::writeText(d.file("afile"), "x"); },
                  {"cannot create output folder"}};
  unwritable.outDir = "afile/sub";
  c.push_back(unwritable);
  std::string missingFolder = withVolume("procedural: sphere");
  missingFolder.replace(missingFolder.find("path: o.exr"), 11, "path: no/such/o.exr");
  c.push_back({"output_folder_missing", missingFolder, nullptr, {"no/such", "does not exist"}});
  return c;
}

class BadInput : public ::testing::TestWithParam<Case> {};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

}  // namespace

TEST_P(BadInput, ClearErrorNonZeroExitNoOutput) {
  const Case& c = GetParam();
  test::TempDir dir;
  test::writeText(dir.file("g.yaml"), c.graph);
  if (c.prepare) c.prepare(dir);
  const auto before = dir.listing();
  std::string out;
  const std::string env = c.env.empty() ? "" : "env " + c.env;
  const int rc =
      test::runStrataWith(env, "render " + dir.file("g.yaml") + " -o " + dir.file(c.outDir), &out);
  EXPECT_EQ(rc, 1) << out;  // 1: the graph failed; never a crash (signals give -1)
  for (const auto& e : c.expect)
    EXPECT_NE(out.find(e), std::string::npos) << "missing '" << e << "' in:\n" << out;
  if (c.outDir == "out") {
    EXPECT_NE(out.find("0 rendered, 1 failed"), std::string::npos) << out;
  }
  // Nothing new beside the inputs, and an empty output folder.
  auto after = dir.listing();
  after.erase(std::remove(after.begin(), after.end(), "out"), after.end());
  EXPECT_EQ(after, before);
  if (std::filesystem::is_directory(dir.file("out"))) {
    EXPECT_TRUE(std::filesystem::is_empty(dir.file("out"))) << c.name;
  }
  if (c.validate) {
    std::string v;
    EXPECT_EQ(test::runStrataWith(env, "validate " + dir.file("g.yaml"), &v), 1) << v;
    for (const auto& e : c.expect)
      EXPECT_NE(v.find(e), std::string::npos) << "validate: missing '" << e << "' in:\n" << v;
    auto again = dir.listing();
    again.erase(std::remove(again.begin(), again.end(), "out"), again.end());
    EXPECT_EQ(again, before);
  }
}

INSTANTIATE_TEST_SUITE_P(AllCases, BadInput, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });
