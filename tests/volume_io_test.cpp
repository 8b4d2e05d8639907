// Volume readers: raw (plain and gzip, every voxel type, both byte orders) and the medical
// formats through ITK, against fixtures written here.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <fstream>

#include "graph/diagnostics.h"
#include "io/volume_io.h"
#include "support/test_support.h"

#ifdef STRATA_TEST_ITK
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#endif

using namespace strata;
using namespace strata::io;

namespace {

// What a GL with 2048³ textures (llvmpipe's limit) lets a volume be.
io::VolumeReadOptions gl2048() {
  io::VolumeReadOptions o;
  o.maxDim = 2048;
  return o;
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
}

void writeGzip(const std::string& path, const std::vector<unsigned char>& b) {
  gzFile gz = gzopen(path.c_str(), "wb");
  gzwrite(gz, b.data(), unsigned(b.size()));
  gzclose(gz);
}

std::vector<unsigned char> ramp16(int n, bool bigEndian) {
  std::vector<unsigned char> b;
  for (int i = 0; i < n; ++i) {
    const uint16_t v = uint16_t(i * 300);
    if (bigEndian) {
      b.push_back(v >> 8);
      b.push_back(v & 0xff);
    } else {
      b.push_back(v & 0xff);
      b.push_back(v >> 8);
    }
  }
  return b;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RawVolume, ReadsBigEndian16BitPlainAndGzip) {
  test::TempDir dir;
  writeBytes(dir.file("v.raw"), ramp16(4 * 3 * 2, true));
  writeGzip(dir.file("v.raw.gz"), ramp16(4 * 3 * 2, true));
  for (const char* name : {"v.raw", "v.raw.gz"}) {
    RawVolumeSpec s;
    s.path = dir.file(name);
    s.dims = {4, 3, 2};
    s.type = VoxelType::UInt16;
    s.bigEndian = true;
    s.spacing = {1, 1, 2};
    const VolumeData v = readRawVolume(s, 2048);
    ASSERT_EQ(v.voxels.size(), 24u);
    for (int i = 0; i < 24; ++i) EXPECT_EQ(v.voxels[i], i * 300.0f) << name;
    EXPECT_EQ(v.spacing.z, 2.0);
  }
}

TEST(RawVolume, EveryVoxelTypeDecodes) {
  test::TempDir dir;
  struct Case {
    VoxelType t;
    std::vector<unsigned char> bytes;
    float expect;
  };
  float f = -2.5f;
  double dbl = 1e10;
  std::vector<unsigned char> fb(4), db(8);
  std::memcpy(fb.data(), &f, 4);
  std::memcpy(db.data(), &dbl, 8);
  const std::vector<Case> cases = {{VoxelType::UInt8, {200}, 200},
                                   {VoxelType::Int8, {0xff}, -1},
                                   {VoxelType::Int16, {0x00, 0x80}, -32768},
                                   {VoxelType::UInt32, {1, 0, 1, 0}, 65537},
                                   {VoxelType::Int32, {0xfe, 0xff, 0xff, 0xff}, -2},
                                   {VoxelType::Float32, fb, -2.5f},
                                   {VoxelType::Float64, db, 1e10f}};
  for (const auto& c : cases) {
    writeBytes(dir.file("v.raw"), c.bytes);
    RawVolumeSpec s;
    s.path = dir.file("v.raw");
    s.dims = {1, 1, 1};
    s.type = c.t;
    EXPECT_EQ(readRawVolume(s, 2048).voxels[0], c.expect) << voxelTypeNames()[int(c.t)];
  }
}

TEST(RawVolume, SizeMismatchesAreClear) {
  test::TempDir dir;
  writeBytes(dir.file("short.raw"), std::vector<unsigned char>(100));
  RawVolumeSpec s;
  s.path = dir.file("short.raw");
  s.dims = {8, 8, 8};
  EXPECT_NE(errorOf([&] {
              readRawVolume(s, 2048);
            }).find("file has 100 bytes, but header 0 + 8x8x8 uint8 needs 512 (truncated?)"),
            std::string::npos);
  s.dims = {4, 4, 4};
  EXPECT_NE(errorOf([&] { readRawVolume(s, 2048); }).find("(wrong dims or type?)"),
            std::string::npos);
}

TEST(RawVolume, TruncatedAndCorruptGzipAreClear) {
  test::TempDir dir;
  writeGzip(dir.file("v.raw.gz"), std::vector<unsigned char>(4096, 7));
  RawVolumeSpec s;
  s.path = dir.file("v.raw.gz");
  s.dims = {16, 16, 32};  // needs 8192
  EXPECT_NE(errorOf([&] { readRawVolume(s, 2048); }).find("truncated"), std::string::npos);
  // Cut the compressed stream in half: zlib reports the unexpected end.
  std::ifstream in(dir.file("v.raw.gz"), std::ios::binary);
  std::vector<unsigned char> gz((std::istreambuf_iterator<char>(in)), {});
  gz.resize(gz.size() / 2);
  writeBytes(dir.file("cut.raw.gz"), gz);
  s.path = dir.file("cut.raw.gz");
  s.dims = {16, 16, 16};
  const std::string e = errorOf([&] { readRawVolume(s, 2048); });
  EXPECT_TRUE(e.find("truncated") != std::string::npos || e.find("corrupt") != std::string::npos)
      << e;
}

TEST(RawVolume, DimsAreCheckedBeforeAnyRead) {
  EXPECT_NE(errorOf([] {
              checkVolumeDims("f", 3000000000LL, 3000000000LL, 3000000000LL, 0);
            }).find("exceed"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              checkVolumeDims("f", 4096, 1, 1, 2048);
            }).find("largest 3D texture (2048 per axis)"),
            std::string::npos);
  EXPECT_NE(errorOf([] { checkVolumeDims("f", 0, 1, 1, 2048); }).find("must all be positive"),
            std::string::npos);
  EXPECT_NE(errorOf([] { checkVolumeDims("f", 1 << 20, 1 << 20, 1 << 20, 1 << 20); }).find("2^33"),
            std::string::npos);
  // No file is touched: the path does not exist, and the dims error comes first.
  RawVolumeSpec s;
  s.path = "/nonexistent/v.raw";
  s.dims = {1 << 30, 1 << 30, 4};
  EXPECT_NE(errorOf([&] { readRawVolume(s, 2048); }).find("largest 3D texture"), std::string::npos);
}

#ifdef STRATA_TEST_ITK
namespace {

// Writes a 5×4×3 int16 ramp with spacing (0.5, 1, 2) through the given ITK writer.
void writeFixture(itk::ImageIOBase* io, const std::string& path) {
  io->SetNumberOfDimensions(3);
  const size_t dims[3] = {5, 4, 3};
  const double sp[3] = {0.5, 1, 2};
  for (int i = 0; i < 3; ++i) {
    io->SetDimensions(i, dims[i]);
    io->SetSpacing(i, sp[i]);
    io->SetOrigin(i, 0);
  }
  io->SetComponentType(itk::IOComponentEnum::SHORT);
  io->SetPixelType(itk::IOPixelEnum::SCALAR);
  io->SetNumberOfComponents(1);
  io->SetFileName(path);
  itk::ImageIORegion region(3);
  for (int i = 0; i < 3; ++i) {
    region.SetIndex(i, 0);
    region.SetSize(i, dims[i]);
  }
  io->SetIORegion(region);
  std::vector<int16_t> data(60);
  for (int i = 0; i < 60; ++i) data[i] = int16_t(i * 10 - 100);
  io->Write(data.data());
}

}  // namespace

TEST(MedicalFormats, NiftiNrrdAndMetaImageReadTheSameVolume) {
  test::TempDir dir;
  writeFixture(itk::NiftiImageIO::New(), dir.file("v.nii.gz"));
  writeFixture(itk::NiftiImageIO::New(), dir.file("v.nii"));
  writeFixture(itk::NrrdImageIO::New(), dir.file("v.nrrd"));
  writeFixture(itk::MetaImageIO::New(), dir.file("v.mha"));
  for (const char* name : {"v.nii.gz", "v.nii", "v.nrrd", "v.mha"}) {
    const VolumeData v = readVolumeFile(dir.file(name), gl2048());
    ASSERT_EQ(v.dims, glm::ivec3(5, 4, 3)) << name;
    EXPECT_NEAR(v.spacing.x, 0.5, 1e-6) << name;
    EXPECT_NEAR(v.spacing.z, 2.0, 1e-6) << name;
    for (int i = 0; i < 60; ++i) ASSERT_EQ(v.voxels[i], float(i * 10 - 100)) << name;
  }
}

TEST(MedicalFormats, DetachedHeadersAndBadFilesAreClear) {
  test::TempDir dir;
  // NRRD with a detached header (.nhdr) written by hand, data too short.
  test::writeText(dir.file("v.nhdr"),
                  "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nspacings: 1 1 1\n"
                  "encoding: raw\ndata file: v.bin\n");
  writeBytes(dir.file("v.bin"), std::vector<unsigned char>(64, 9));
  EXPECT_EQ(readVolumeFile(dir.file("v.nhdr"), gl2048()).voxels[63], 9.0f);
  writeBytes(dir.file("v.bin"), std::vector<unsigned char>(10, 9));
  EXPECT_NE(errorOf([&] { readVolumeFile(dir.file("v.nhdr"), gl2048()); })
                .find("holds 10 bytes of voxel data in the file, but the header's 4x4x4 uint8 "
                      "needs 64 (cut off?)"),
            std::string::npos);
  // Unsupported voxel type: 64-bit integers.
  test::writeText(dir.file("l.nhdr"),
                  "NRRD0004\ntype: int64\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nendian: "
                  "little\ndata file: l.bin\n");
  writeBytes(dir.file("l.bin"), std::vector<unsigned char>(64, 0));
  EXPECT_NE(
      errorOf([&] { readVolumeFile(dir.file("l.nhdr"), gl2048()); }).find("unsupported voxel type"),
      std::string::npos);
  // Too large for the GL limit: refused from the header alone.
  test::writeText(
      dir.file("big.nhdr"),
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4096 2 2\nencoding: raw\ndata file: v.bin\n");
  EXPECT_NE(
      errorOf([&] { readVolumeFile(dir.file("big.nhdr"), gl2048()); }).find("largest 3D texture"),
      std::string::npos);
  test::writeText(dir.file("junk.nii"), "this is not nifti");
  EXPECT_NE(errorOf([&] { readVolumeFile(dir.file("junk.nii"), gl2048()); }).find("junk.nii"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readVolumeFile(dir.file("none.mha"), gl2048()); }).find("not found"),
            std::string::npos);
  EXPECT_NE(
      errorOf([&] { readVolumeFile(dir.file("v.xyz"), gl2048()); }).find("unknown volume format"),
      std::string::npos);
}
#endif
