// The strict readers: one case per way a volume file can be broken. Each fixture is made here,
// byte by byte; each error must name the file and say what is wrong, before ITK reads a voxel.
// (What a user sees from the command line — exit 1, nothing written, validate saying the same —
// is in bad_input_test.cpp.)
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "base/error.h"
#include "io/volume_headers.h"
#include "io/volume_io.h"
#include "support/test_support.h"
#include "support/volume_fixtures.h"

using namespace strata;
using namespace strata::io;
using test::Bytes;
using test::Nifti;

namespace {

// What a GL with 2048³ textures (llvmpipe's limit) lets a volume be.
io::VolumeReadOptions gl2048() {
  io::VolumeReadOptions o;
  o.maxDim = 2048;
  return o;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

struct Broken {
  std::string name;
  std::string file;                                // read this (in the temp dir)
  std::function<void(const test::TempDir&)> make;  // writes the fixture
  std::vector<std::string> expect;                 // substrings of the message
};

Bytes cut(Bytes b, size_t n) {
  b.resize(b.size() - n);
  return b;
}

void nifti(const test::TempDir& d, const std::string& name, const std::function<void(Nifti&)>& f) {
  Nifti n = Nifti::ramp();
  f(n);
  test::writeBytes(d.file(name), n.bytes());
}

// MetaImage header for the 4×3×2 int16 ramp; `extra` replaces keys as written.
std::string mha(const std::string& dataFile, const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
         "ElementSpacing = 1 1 2\nBinaryData = True\nBinaryDataByteOrderMSB = False\n" +
         extra + "ElementDataFile = " + dataFile + "\n";
}

std::string nrrd(const std::string& extra) {
  return "NRRD0004\ntype: int16\ndimension: 3\nsizes: 4 3 2\nendian: little\n" + extra;
}

Bytes rampBytes() {
  return Nifti::ramp().data;
}

Bytes operator+(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Bytes text(const std::string& s) {
  return Bytes(s.begin(), s.end());
}

std::vector<Broken> cases() {
  std::vector<Broken> c;
  // --- the NIfTI cases ---
  c.push_back(
      {"nifti_data_short",
       "v.nii",
       [](auto& d) { test::writeBytes(d.file("v.nii"), cut(Nifti::ramp().bytes(), 10)); },
       {"holds 38 bytes of voxel data after vox_offset 352", "4x3x2 int16 needs 48 (cut off?)"}});
  c.push_back({"nifti_gz_cut_short",
               "v.nii.gz",
               [](auto& d) {
                 const Bytes gz = test::gzipBytes(Nifti::ramp().bytes());
                 test::writeBytes(d.file("v.nii.gz"), cut(gz, 6));  // part of the trailer
               },
               {"gzip stream is cut short", "without the trailer"}});
  c.push_back({"nifti_gz_cut_in_data",
               "v.nii.gz",
               [](auto& d) {
                 const Bytes gz = test::gzipBytes(Nifti::ramp().bytes());
                 test::writeBytes(d.file("v.nii.gz"), cut(gz, gz.size() / 2));
               },
               {"gzip stream is cut short"}});
  c.push_back({"nifti_dim_zero",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.dim[1] = 0; }); },
               {"dim[2] is 0 (every dimension must be at least 1)"}});
  c.push_back({"nifti_dim_negative",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.dim[2] = -2; }); },
               {"dim[3] is -2"}});
  c.push_back({"nifti_vox_offset_beyond_end",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.voxOffset = 100000; }); },
               {"vox_offset 100000 is beyond the end of the file (400 bytes)"}});
  c.push_back({"nifti_bitpix_disagrees",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.bitpix = 8; }); },
               {"bitpix is 8, but datatype 4 (int16) has 16 bits per voxel"}});
  c.push_back({"nifti_no_magic",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.magic = std::string(4, '\0'); }); },
               {"has no NIfTI magic", "Analyze 7.5"}});
  // --- NIfTI beyond the issue ---
  c.push_back({"nifti_gz_crc_wrong",
               "v.nii.gz",
               [](auto& d) {
                 Bytes gz = test::gzipBytes(Nifti::ramp().bytes());
                 gz[gz.size() - 8] ^= 0xff;  // CRC-32 in the trailer
                 test::writeBytes(d.file("v.nii.gz"), gz);
               },
               {"gzip data is corrupt (incorrect data check)"}});
  c.push_back({"nifti_gz_length_wrong",
               "v.nii.gz",
               [](auto& d) {
                 Bytes gz = test::gzipBytes(Nifti::ramp().bytes());
                 gz[gz.size() - 4] ^= 0x01;  // ISIZE in the trailer
                 test::writeBytes(d.file("v.nii.gz"), gz);
               },
               {"gzip data is corrupt (incorrect length check)"}});
  c.push_back(
      {"nifti_gz_named_nii",
       "v.nii",
       [](auto& d) { test::writeBytes(d.file("v.nii"), test::gzipBytes(Nifti::ramp().bytes())); },
       {"gzip-compressed but named .nii"}});
  c.push_back({"nifti_header_short",
               "v.nii",
               [](auto& d) { test::writeBytes(d.file("v.nii"), Bytes(200, 0)); },
               {"too short for a NIfTI-1 header: 200 of 348 bytes"}});
  c.push_back({"nifti_sizeof_hdr",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.sizeofHdr = 1234; }); },
               {"sizeof_hdr is 1234", "must be 348"}});
  c.push_back({"nifti_2",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.sizeofHdr = 540; }); },
               {"NIfTI-2"}});
  c.push_back(
      {"nifti_pair_magic",
       "v.nii",
       [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.magic = std::string("ni1\0", 4); }); },
       {"magic 'ni1'", "separate .img"}});
  c.push_back({"nifti_ndim_zero",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.ndim = 0; }); },
               {"dim[0] (the number of dimensions) is 0"}});
  c.push_back({"nifti_time_series",
               "v.nii",
               [](auto& d) {
                 nifti(d, "v.nii", [](Nifti& n) {
                   n.ndim = 4;
                   n.dim[3] = 2;
                   n.data = n.data + n.data;
                 });
               },
               {"time series (dim[4] = 2 frames)"}});
  c.push_back({"nifti_unsupported_type",
               "v.nii",
               [](auto& d) {
                 nifti(d, "v.nii", [](Nifti& n) {
                   n.datatype = 32;
                   n.bitpix = 64;
                 });
               },
               {"unsupported voxel type complex64"}});
  c.push_back({"nifti_unknown_type",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.datatype = 3; }); },
               {"unknown datatype code 3"}});
  c.push_back({"nifti_vox_offset_inside_header",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.voxOffset = 100; }); },
               {"vox_offset 100 is not a whole number of bytes at or after the 348-byte header"}});
  // (A slope of 0, NaN or ±Inf reads unscaled: NiftiUnusableSlopeReadsTheStoredValues.)
  c.push_back({"nifti_inter_nan_with_slope",
               "v.nii",
               [](auto& d) {
                 nifti(d, "v.nii", [](Nifti& n) {
                   n.sclSlope = 2;
                   n.sclInter = std::nanf("");
                 });
               },
               {"scl_inter is nan (must be a finite number when scl_slope is 2)"}});
  c.push_back({"nifti_pixdim_zero",
               "v.nii",
               [](auto& d) { nifti(d, "v.nii", [](Nifti& n) { n.pixdim[2] = 0; }); },
               {"pixdim[3] (the voxel size) is 0", "give 'spacing"}});
  // --- MetaImage ---
  c.push_back(
      {"mha_data_short",
       "v.mha",
       [](auto& d) { test::writeBytes(d.file("v.mha"), text(mha("LOCAL")) + cut(rampBytes(), 8)); },
       {"holds 40 bytes of voxel data after its header", "4x3x2 int16 needs 48"}});
  c.push_back({"mhd_data_file_missing",
               "v.mhd",
               [](auto& d) { test::writeText(d.file("v.mhd"), mha("v.raw")); },
               {"its data file", "v.raw is not found"}});
  c.push_back({"mhd_data_short",
               "v.mhd",
               [](auto& d) {
                 test::writeText(d.file("v.mhd"), mha("v.raw"));
                 test::writeBytes(d.file("v.raw"), cut(rampBytes(), 2));
               },
               {"v.raw: holds 46 bytes of voxel data in the file", "needs 48"}});
  c.push_back({"mha_compressed_cut",
               "v.mha",
               [](auto& d) {
                 Bytes z(rampBytes().size() * 2);
                 uLongf n = z.size();
                 const Bytes raw = rampBytes();
                 compress(z.data(), &n, raw.data(), raw.size());
                 z.resize(n - 3);
                 test::writeBytes(d.file("v.mha"),
                                  text(mha("LOCAL", "CompressedData = True\n")) + z);
               },
               {"compressed stream is cut short"}});
  c.push_back({"mha_unsupported_type",
               "v.mha",
               [](auto& d) {
                 std::string h = mha("LOCAL");
                 h.replace(h.find("MET_SHORT"), 9, "MET_LONG_LONG");
                 test::writeBytes(d.file("v.mha"),
                                  text(h) + rampBytes() + rampBytes() + rampBytes() + rampBytes());
               },
               {"unsupported voxel type MET_LONG_LONG"}});
  c.push_back({"mha_dimsize_count",
               "v.mha",
               [](auto& d) {
                 std::string h = mha("LOCAL");
                 h.replace(h.find("4 3 2"), 5, "4 3");
                 test::writeBytes(d.file("v.mha"), text(h) + rampBytes());
               },
               {"DimSize has 2 entries, but NDims is 3"}});
  c.push_back({"mha_2d",
               "v.mha",
               [](auto& d) {
                 std::string h = mha("LOCAL");
                 h.replace(h.find("NDims = 3"), 9, "NDims = 2");
                 h.replace(h.find("4 3 2"), 5, "4 3");
                 h.replace(h.find("1 1 2"), 5, "1 1");
                 test::writeBytes(d.file("v.mha"), text(h) + cut(rampBytes(), 24));
               },
               {"a 2-dimensional MetaImage is an image, not a volume (NDims = 2); strata reads "
                "3D volumes"}});
  c.push_back({"mha_channels",
               "v.mha",
               [](auto& d) {
                 test::writeBytes(
                     d.file("v.mha"),
                     text(mha("LOCAL", "ElementNumberOfChannels = 3\n")) + rampBytes());
               },
               {"3 channels per voxel"}});
  c.push_back({"mha_list",
               "v.mha",
               [](auto& d) { test::writeText(d.file("v.mha"), mha("LIST")); },
               {"data in several files"}});
  c.push_back({"mha_no_data_file_line",
               "v.mha",
               [](auto& d) { test::writeText(d.file("v.mha"), "ObjectType = Image\nNDims = 3\n"); },
               {"no 'ElementDataFile' line"}});
  // --- NRRD ---
  c.push_back({"nrrd_attached_short",
               "v.nrrd",
               [](auto& d) {
                 test::writeBytes(d.file("v.nrrd"),
                                  text(nrrd("encoding: raw\n\n")) + cut(rampBytes(), 1));
               },
               {"holds 47 bytes of voxel data after its header", "needs 48"}});
  c.push_back({"nrrd_gzip_cut",
               "v.nrrd",
               [](auto& d) {
                 test::writeBytes(d.file("v.nrrd"), text(nrrd("encoding: gzip\n\n")) +
                                                        cut(test::gzipBytes(rampBytes()), 5));
               },
               {"gzip stream is cut short"}});
  c.push_back({"nrrd_no_endian",
               "v.nrrd",
               [](auto& d) {
                 std::string h = nrrd("encoding: raw\n\n");
                 h.erase(h.find("endian: little\n"), 15);
                 test::writeBytes(d.file("v.nrrd"), text(h) + rampBytes());
               },
               {"no 'endian' field"}});
  c.push_back({"nrrd_unknown_field",
               "v.nrrd",
               [](auto& d) {
                 test::writeBytes(d.file("v.nrrd"), text(nrrd("encodng: raw\n\n")) + rampBytes());
               },
               {"line 6: unknown NRRD field 'encodng'"}});
  c.push_back({"nrrd_size_zero",
               "v.nrrd",
               [](auto& d) {
                 std::string h = nrrd("encoding: raw\n\n");
                 h.replace(h.find("4 3 2"), 5, "4 0 2");
                 test::writeBytes(d.file("v.nrrd"), text(h));
               },
               {"sizes entry 2 is '0'"}});
  c.push_back({"nrrd_bzip2",
               "v.nrrd",
               [](auto& d) { test::writeText(d.file("v.nrrd"), nrrd("encoding: bzip2\n\n")); },
               {"bzip2"}});
  c.push_back({"nrrd_byte_skip_past_end",
               "v.nhdr",
               [](auto& d) {
                 test::writeText(d.file("v.nhdr"),
                                 nrrd("encoding: raw\nbyte skip: 1000\ndata file: v.raw\n"));
                 test::writeBytes(d.file("v.raw"), rampBytes());
               },
               {"skips 1000 bytes, past the end of the file (48 bytes)"}});
  c.push_back({"nrrd_ascii_short",
               "v.nhdr",
               [](auto& d) {
                 test::writeText(d.file("v.nhdr"), nrrd("encoding: ascii\ndata file: v.txt\n"));
                 test::writeText(d.file("v.txt"), "1 2 3 4 5\n");
               },
               {"holds 5 numbers", "needs 24"}});
  c.push_back({"nrrd_spacing_zero",
               "v.nrrd",
               [](auto& d) {
                 test::writeBytes(d.file("v.nrrd"),
                                  text(nrrd("encoding: raw\nspacings: 1 0 1\n\n")) + rampBytes());
               },
               {"axis 2 has spacing 0"}});
  c.push_back({"mha_spacing_zero",
               "v.mha",
               [](auto& d) {
                 std::string h = mha("LOCAL");
                 h.replace(h.find("ElementSpacing = 1 1 2"), 22, "ElementSpacing = 1 0 2");
                 test::writeBytes(d.file("v.mha"), text(h) + rampBytes());
               },
               {"axis 2 has spacing 0"}});
  c.push_back({"nrrd_directions_without_space",
               "v.nrrd",
               [](auto& d) {
                 test::writeBytes(
                     d.file("v.nrrd"),
                     text(nrrd("encoding: raw\nspace directions: (1,0,0) (0,1,0) (0,0,2)\n\n")) +
                         rampBytes());
               },
               {"'space directions' needs a 'space'"}});
  c.push_back({"nrrd_no_magic",
               "v.nrrd",
               [](auto& d) { test::writeText(d.file("v.nrrd"), "NRRDX\ntype: int16\n"); },
               {"not a NRRD file"}});
  return c;
}

class BrokenVolume : public ::testing::TestWithParam<Broken> {};

void PrintTo(const Broken& b, std::ostream* os) {
  *os << b.name;
}

}  // namespace

TEST_P(BrokenVolume, RefusedWithTheFileAndWhatIsWrong) {
  const Broken& b = GetParam();
  test::TempDir dir;
  b.make(dir);
  const std::string path = dir.file(b.file);
  const std::string e = errorOf([&] { readVolumeFile(path, gl2048()); });
  ASSERT_FALSE(e.empty()) << b.name << ": read without an error";
  EXPECT_NE(e.find(dir.path().string()), std::string::npos) << "the message names no file: " << e;
  for (const auto& x : b.expect)
    EXPECT_NE(e.find(x), std::string::npos) << "'" << x << "' not in: " << e;
  // The header checks alone (what the lean build and the fuzzer run) refuse it too.
  EXPECT_FALSE(errorOf([&] { checkVolumeFile(path, {2048, false}); }).empty()) << b.name;
}

INSTANTIATE_TEST_SUITE_P(EveryCase, BrokenVolume, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(StrictReaders, SoundFilesReadTheSameInEveryFormat) {
  test::TempDir dir;
  const Bytes raw = rampBytes();
  test::writeBytes(dir.file("v.nii"), Nifti::ramp().bytes());
  test::writeBytes(dir.file("v.nii.gz"), test::gzipBytes(Nifti::ramp().bytes()));
  Nifti big = Nifti::ramp();
  big.bigEndian = true;
  test::writeBytes(dir.file("big.nii"), big.bytes());
  test::writeBytes(dir.file("v.mha"), text(mha("LOCAL")) + raw);
  test::writeText(dir.file("v.mhd"), mha("v.raw"));
  test::writeBytes(dir.file("v.raw"), raw);
  test::writeBytes(dir.file("v.nrrd"), text(nrrd("encoding: raw\nspacings: 1 1 2\n\n")) + raw);
  test::writeBytes(dir.file("z.nrrd"),
                   text(nrrd("encoding: gzip\nspacings: 1 1 2\n\n")) + test::gzipBytes(raw));
  test::writeText(
      dir.file("v.nhdr"),
      nrrd("encoding: raw\nspace: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) "
           "(0,0,2)\ndata file: v.raw\n"));
  for (const char* name :
       {"v.nii", "v.nii.gz", "big.nii", "v.mha", "v.mhd", "v.nrrd", "z.nrrd", "v.nhdr"}) {
    const VolumeData v = readVolumeFile(dir.file(name), gl2048());
    ASSERT_EQ(v.dims, glm::ivec3(4, 3, 2)) << name;
    EXPECT_EQ(v.spacing.z, 2.0) << name;
    for (int i = 0; i < 24; ++i)
      ASSERT_EQ(v.voxels[i], float(i * 10 - 100)) << name << " voxel " << i;
    EXPECT_TRUE(v.warnings.empty()) << name << ": " << v.warnings.front();
  }
}

TEST(StrictReaders, NiftiSlopeAndInterceptAreApplied) {
  // ITK applies scl_slope/scl_inter (strata did before this check too); value = 2 · stored − 10.
  test::TempDir dir;
  Nifti n = Nifti::ramp();
  n.sclSlope = 2;
  n.sclInter = -10;
  test::writeBytes(dir.file("s.nii"), n.bytes());
  const VolumeData v = readVolumeFile(dir.file("s.nii"), gl2048());
  for (int i = 0; i < 24; ++i) ASSERT_EQ(v.voxels[i], 2.0f * float(i * 10 - 100) - 10.0f) << i;
  EXPECT_EQ(v.slope, 2.0);
  EXPECT_EQ(v.intercept, -10.0);
  // A slope of 0 means unscaled (nifti1.h).
  n.sclSlope = 0;
  n.sclInter = 0;
  test::writeBytes(dir.file("u.nii"), n.bytes());
  EXPECT_EQ(readVolumeFile(dir.file("u.nii"), gl2048()).voxels[3], float(3 * 10 - 100));
}

// nifti1.h scales only by a non-zero slope; niftilib and nibabel read a slope of 0, NaN or ±Inf
// as no scaling, the intercept ignored. ITK 5.2 alone would add scl_inter (and return float),
// so each case compares against the stored values bit for bit, with the warning that says so.
TEST(StrictReaders, NiftiUnusableSlopeReadsTheStoredValues) {
  struct Slope {
    const char* name;
    float slope, inter;
    std::string warning;  // "" for none
  };
  const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
  const Slope slopes[] = {
      {"nan", nan, 0, "scl_slope is nan: read as no scaling, as niftilib and nibabel do"},
      {"nan_inter", nan, 1000,
       "scl_slope is nan: read as no scaling, as niftilib and nibabel do "
       "(scl_inter 1000 ignored)"},
      {"inf_inter", inf, 1000, "scl_slope is inf: read as no scaling"},
      {"minus_inf_inter", -inf, 1000, "scl_slope is -inf: read as no scaling"},
      {"zero_inter", 0, 1000,
       "scl_slope is 0 with scl_inter 1000: read as no scaling (the intercept ignored), as "
       "nifti1.h says and niftilib and nibabel do"},
      {"zero", 0, 0, ""},
  };
  // int16 (which ITK would promote to float to rescale) and float32 voxels that x + 1000 − 1000
  // rounds in float: subtracting what ITK added afterwards would not give them back.
  std::vector<float> stored(24);
  int rounded = 0;
  for (int i = 0; i < 24; ++i) {
    stored[i] = float(i) * 0.1f - 1.05f;
    rounded += float(float(double(stored[i]) + 1000) - 1000.0f) != stored[i];
  }
  ASSERT_GT(rounded, 12);
  test::TempDir dir;
  for (const bool isFloat : {false, true})
    for (const Slope& s : slopes) {
      const std::string what = std::string(s.name) + (isFloat ? " float32" : " int16");
      Nifti n = Nifti::ramp();
      n.sclSlope = s.slope;
      n.sclInter = s.inter;
      if (isFloat) {
        n.datatype = 16;
        n.bitpix = 32;
        const auto* b = reinterpret_cast<const unsigned char*>(stored.data());
        n.data.assign(b, b + 24 * sizeof(float));
      }
      test::writeBytes(dir.file("s.nii"), n.bytes());
      const VolumeData v = readVolumeFile(dir.file("s.nii"), gl2048());
      for (int i = 0; i < 24; ++i)
        ASSERT_EQ(v.voxels[i], isFloat ? stored[i] : float(i * 10 - 100)) << what << " voxel " << i;
      EXPECT_EQ(v.slope, 1.0) << what;
      EXPECT_EQ(v.intercept, 0.0) << what;
      if (s.warning.empty()) {
        EXPECT_TRUE(v.warnings.empty()) << what << ": " << v.warnings.front();
      } else {
        ASSERT_EQ(v.warnings.size(), 1u) << what;
        EXPECT_NE(v.warnings[0].find(dir.file("s.nii") + ": " + s.warning), std::string::npos)
            << what << ": " << v.warnings[0];
      }
    }
}

// niftilib, inside ITK, sets every NaN and ±Inf float voxel to 0 as it reads; strata puts them
// back (scaled), so a NIfTI's NaN is NaN as in every other format, not a value inside the data.
TEST(StrictReaders, NiftiNanAndInfinityStayWhatTheFileHolds) {
  const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
  std::vector<double> stored(24);
  for (int i = 0; i < 24; ++i) stored[i] = i * 0.5 - 3;
  stored[2] = nan;
  stored[9] = inf;
  stored[17] = -inf;
  struct Variant {
    std::string file;
    bool float64, big;
    float slope, inter;
  } variants[] = {
      {"f.nii", false, false, 1, 0},     {"f.nii.gz", false, false, 1, 0},
      {"b.nii", false, true, 1, 0},      {"d.nii", true, false, 1, 0},
      {"s.nii.gz", false, false, -2, 1},
  };
  test::TempDir dir;
  for (const Variant& w : variants) {
    Nifti n = Nifti::ramp();
    n.datatype = w.float64 ? 64 : 16;
    n.bitpix = w.float64 ? 64 : 32;
    n.bigEndian = w.big;
    n.sclSlope = w.slope;
    n.sclInter = w.inter;
    n.data.clear();
    for (double x : stored) {
      unsigned char b[8];
      const float f = float(x);
      std::memcpy(b, w.float64 ? static_cast<const void*>(&x) : &f, n.bitpix / 8);
      if (w.big) std::reverse(b, b + n.bitpix / 8);
      n.data.insert(n.data.end(), b, b + n.bitpix / 8);
    }
    const Bytes bytes = n.bytes();
    test::writeBytes(dir.file(w.file), w.file.ends_with(".gz") ? test::gzipBytes(bytes) : bytes);
    const VolumeData v = readVolumeFile(dir.file(w.file), gl2048());
    for (int i = 0; i < 24; ++i) {
      const float want = float(w.slope * stored[i] + w.inter);
      if (std::isnan(want))
        EXPECT_TRUE(std::isnan(v.voxels[i])) << w.file << " voxel " << i << ": " << v.voxels[i];
      else
        EXPECT_EQ(v.voxels[i], want) << w.file << " voxel " << i;
    }
    EXPECT_TRUE(v.warnings.empty()) << w.file << ": " << v.warnings.front();
  }
}

TEST(StrictReaders, SpacingInTheGraphOverridesABadOne) {
  test::TempDir dir;
  Nifti n = Nifti::ramp();
  n.pixdim[0] = 0;
  test::writeBytes(dir.file("v.nii"), n.bytes());
  VolumeReadOptions o;
  o.maxDim = 2048;
  o.spacingGiven = true;
  EXPECT_EQ(readVolumeFile(dir.file("v.nii"), o).dims, glm::ivec3(4, 3, 2));
}

// NRRD's "nan" spacing means unknown: the volume reads, with spacing 1 on that axis and a
// warning that says so (an error would refuse files other tools read).
TEST(StrictReaders, NrrdUnknownSpacingIsAWarningAndOne) {
  test::TempDir dir;
  test::writeBytes(dir.file("v.nrrd"),
                   text(nrrd("encoding: raw\nspacings: 1 nan 2\n\n")) + rampBytes());
  const VolumeData v = readVolumeFile(dir.file("v.nrrd"), gl2048());
  EXPECT_EQ(v.dims, glm::ivec3(4, 3, 2));
  EXPECT_EQ(v.spacing, glm::dvec3(1, 1, 2));
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("v.nrrd: axis 2 has no spacing (nan); 1 assumed"), std::string::npos)
      << v.warnings[0];
}

TEST(StrictReaders, TrailingBytesAreAWarningNotAnError) {
  test::TempDir dir;
  test::writeBytes(dir.file("v.nii"), Nifti::ramp().bytes() + Bytes(16, 0));
  const VolumeData v = readVolumeFile(dir.file("v.nii"), gl2048());
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("v.nii: 16 bytes after the voxel data are ignored"),
            std::string::npos)
      << v.warnings[0];
}

TEST(StrictReaders, ItkMessagesAreClassified) {
  // Geometry strata does not apply leaves the voxels sound; anything else does not.
  EXPECT_EQ(classifyItkMessage("sform is not orthonormal, using qform"), ItkSeverity::Warning);
  EXPECT_EQ(classifyItkMessage("MetaImage: M_ReadElements: data not read completely"),
            ItkSeverity::Error);
  EXPECT_EQ(classifyItkMessage("Non uniform sampling or missing slices detected"),
            ItkSeverity::Error);
}

TEST(StrictReaders, CompressedStreamCheck) {
  const Bytes raw(100000, 7);
  const Bytes gz = test::gzipBytes(raw);
  auto check = [&](const Bytes& b, DataEncoding e) {
    size_t at = 0;
    return inflateStream(
        [&](unsigned char* out, size_t n) {
          n = std::min(n, b.size() - at);
          std::copy(b.begin() + at, b.begin() + at + n, out);
          at += n;
          return n;
        },
        e, "mem", 4, 1 << 30);
  };
  EXPECT_EQ(check(gz, DataEncoding::Gzip).uncompressed, raw.size());
  EXPECT_EQ(check(gz + gz, DataEncoding::Gzip).uncompressed, 2 * raw.size());  // two members
  EXPECT_EQ(check(gz + Bytes(5, 0), DataEncoding::Gzip).trailingBytes, 5u);
  EXPECT_NE(errorOf([&] {
              check(Bytes(gz.begin(), gz.end() - 1), DataEncoding::Gzip);
            }).find("cut short"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { check(Bytes(), DataEncoding::Gzip); }).find("empty"), std::string::npos);
  // A small stream that decompresses past the limit stops there: no zip bomb runs to the end.
  EXPECT_NE(errorOf([&] {
              size_t at = 0;
              inflateStream(
                  [&](unsigned char* out, size_t n) {
                    n = std::min(n, gz.size() - at);
                    std::copy(gz.begin() + at, gz.begin() + at + n, out);
                    at += n;
                    return n;
                  },
                  DataEncoding::Gzip, "mem", 0, 1000);
            }).find("more than 1000 bytes"),
            std::string::npos);
}

#ifdef STRATA_TEST_ITK
#include <itkOutputWindow.h>

#include <iostream>

#include "io/itk_messages.h"

TEST(StrictReaders, ItkOutputWindowAndCerrAreRoutedToTheFile) {
  {
    ItkMessageScope scope;
    itk::OutputWindow::GetInstance()->DisplayWarningText(
        "WARNING: In /build/itkNiftiImageIO.cxx, line 1\nNiftiImageIO (0x1): sform is not "
        "orthonormal, using qform\n\n");
    const auto w = checkItkMessages(scope, "f.nii");
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0], "f.nii: ITK: sform is not orthonormal, using qform");
  }
  {
    ItkMessageScope scope;
    std::cerr << "MetaImage: M_ReadElements: data not read completely\n";
    EXPECT_EQ(errorOf([&] { checkItkMessages(scope, "f.mha"); }),
              "f.mha: ITK: MetaImage: M_ReadElements: data not read completely");
  }
  {
    ItkMessageScope scope;
    itk::OutputWindow::GetInstance()->DisplayErrorText("ERROR: In a.cxx, line 2\nX (0x2): bad\n");
    EXPECT_EQ(errorOf([&] { checkItkMessages(scope, "f.nrrd"); }), "f.nrrd: ITK: bad");
  }
}
#endif
