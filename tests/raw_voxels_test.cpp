// Every raw voxel type in both byte orders, with many distinct voxels (a stride or byte-order
// mistake on the second voxel onwards shows), a header to skip, and gzip: the bytes are laid
// out by this test itself, value by value.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "io/volume_io.h"
#include "support/test_support.h"

using namespace strata;
using namespace strata::io;

namespace {

// The value voxel i holds for a type: distinct, signed where the type is, and using high bytes.
double valueFor(VoxelType t, int i) {
  switch (t) {
    case VoxelType::UInt8:
      return (i * 37 + 11) % 256;
    case VoxelType::Int8:
      return (i * 37 + 11) % 256 - 128;
    case VoxelType::UInt16:
      return (i * 4099 + 257) % 65536;
    case VoxelType::Int16:
      return (i * 4099 + 257) % 65536 - 32768;
    case VoxelType::UInt32:
      return double((uint64_t(i) * 16777259u + 65539u) % 4294967296u);
    case VoxelType::Int32:
      return double(int64_t((uint64_t(i) * 16777259u + 65539u) % 4294967296u) - 2147483648LL);
    case VoxelType::Float32:
      return std::ldexp(1.0 + i / 64.0, i % 13 - 6) * (i % 2 ? -1 : 1);
    case VoxelType::Float64:
      return std::ldexp(1.0 + i / 64.0, i % 29 - 14) * (i % 3 ? 1 : -1);
  }
  return 0;
}

// The value's bytes, least significant first, then reversed for big-endian.
std::vector<unsigned char> bytesOf(VoxelType t, double v, bool big) {
  std::vector<unsigned char> b;
  auto integer = [&](int64_t x, int n) {
    for (int k = 0; k < n; ++k) b.push_back((uint64_t(x) >> (8 * k)) & 0xff);
  };
  switch (t) {
    case VoxelType::UInt8:
    case VoxelType::Int8:
      integer(int64_t(v), 1);
      break;
    case VoxelType::UInt16:
    case VoxelType::Int16:
      integer(int64_t(v), 2);
      break;
    case VoxelType::UInt32:
    case VoxelType::Int32:
      integer(int64_t(v), 4);
      break;
    case VoxelType::Float32: {
      const float f = float(v);
      uint32_t u;
      std::memcpy(&u, &f, 4);
      integer(u, 4);
      break;
    }
    case VoxelType::Float64: {
      uint64_t u;
      std::memcpy(&u, &v, 8);
      integer(int64_t(u), 8);
      break;
    }
  }
  if (big) std::reverse(b.begin(), b.end());
  return b;
}

}  // namespace

TEST(RawVoxels, EveryTypeInBothByteOrdersWithDistinctVoxels) {
  test::TempDir dir;
  const glm::ivec3 dims(5, 3, 2);  // 30 voxels, odd row length
  const int n = dims.x * dims.y * dims.z;
  for (int ti = 0; ti < int(voxelTypeNames().size()); ++ti) {
    const VoxelType t = VoxelType(ti);
    for (const bool big : {false, true})
      for (const bool gz : {false, true}) {
        std::vector<unsigned char> bytes(7, 0xAB);  // a header the spec skips
        for (int i = 0; i < n; ++i) {
          const auto b = bytesOf(t, valueFor(t, i), big);
          ASSERT_EQ(int(b.size()), voxelBytes(t));
          bytes.insert(bytes.end(), b.begin(), b.end());
        }
        const std::string path = dir.file(gz ? "v.raw.gz" : "v.raw");
        if (gz) {
          gzFile f = gzopen(path.c_str(), "wb");
          gzwrite(f, bytes.data(), unsigned(bytes.size()));
          gzclose(f);
        } else {
          std::ofstream(path, std::ios::binary)
              .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        }
        RawVolumeSpec s;
        s.path = path;
        s.dims = dims;
        s.type = t;
        s.bigEndian = big;
        s.headerBytes = 7;
        const VolumeData v = readRawVolume(s, 2048);
        const std::string what =
            voxelTypeNames()[size_t(ti)] + (big ? " big" : " little") + (gz ? " gzip" : " plain");
        ASSERT_EQ(int(v.voxels.size()), n) << what;
        for (int i = 0; i < n; ++i)
          ASSERT_EQ(v.voxels[size_t(i)], float(valueFor(t, i))) << what << " voxel " << i;
      }
  }
}
