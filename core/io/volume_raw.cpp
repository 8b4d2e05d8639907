#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "base/error.h"
#include "io/volume_headers.h"
#include "io/volume_io.h"

namespace strata::io {

const std::vector<std::string>& voxelTypeNames() {
  static const std::vector<std::string> names{"uint8",  "int8",  "uint16",  "int16",
                                              "uint32", "int32", "float32", "float64"};
  return names;
}

int voxelBytes(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8:
    case VoxelType::Int8:
      return 1;
    case VoxelType::UInt16:
    case VoxelType::Int16:
      return 2;
    case VoxelType::UInt32:
    case VoxelType::Int32:
    case VoxelType::Float32:
      return 4;
    case VoxelType::Float64:
      return 8;
  }
  return 1;
}

void checkVolumeDims(const std::string& path, int64_t x, int64_t y, int64_t z, int maxDim) {
  const std::string dims = std::to_string(x) + "x" + std::to_string(y) + "x" + std::to_string(z);
  if (x <= 0 || y <= 0 || z <= 0)
    throw Error(path + ": dimensions " + dims + " must all be positive");
  // Reject before multiplying: the product of three in-range dims cannot overflow 64 bits.
  const int64_t limit = maxDim > 0 ? maxDim : (int64_t(1) << 20);
  if (x > limit || y > limit || z > limit)
    throw Error(path + ": dimensions " + dims + " exceed the largest 3D texture (" +
                std::to_string(limit) + " per axis) this GL supports");
  const uint64_t voxels = uint64_t(x) * uint64_t(y) * uint64_t(z);
  if (voxels > (uint64_t(1) << 33))
    throw Error(path + ": dimensions " + dims + " give " + std::to_string(voxels) +
                " voxels, more than strata loads into one texture (2^33)");
}

std::string orientationCode(const VolumeData& v) {
  if (!v.hasDirection) return "";
  // ITK's patient space is LPS: +x left, +y posterior, +z superior.
  static const char pos[3] = {'L', 'P', 'S'}, neg[3] = {'R', 'A', 'I'};
  std::string code;
  for (int axis = 0; axis < 3; ++axis) {
    const glm::dvec3 d = v.direction[axis];
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(d[i]) > std::abs(d[k])) k = i;
    code += d[k] >= 0 ? pos[k] : neg[k];
  }
  return code;
}

std::string directionText(const VolumeData& v) {
  std::string t;
  char buf[32];
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 3; ++i) {
      // Six decimals: enough to see an oblique acquisition, short enough for a header.
      double x = std::round(v.direction[axis][i] * 1e6) / 1e6;
      if (x == 0) x = 0;  // no "-0"
      std::snprintf(buf, sizeof buf, "%.6g", x);
      if (!t.empty()) t += ' ';
      t += buf;
    }
  return t;
}

bool isDicomPath(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return true;
  std::ifstream f(path, std::ios::binary);
  char b[132];
  f.read(b, 132);
  return f.gcount() == 132 && std::memcmp(b + 128, "DICM", 4) == 0;
}

bool isRawPath(const std::string& path) {
  std::string p = path;
  std::transform(p.begin(), p.end(), p.begin(), ::tolower);
  if (p.size() > 3 && p.ends_with(".gz")) p.resize(p.size() - 3);
  return p.ends_with(".raw") || p.ends_with(".bin") || p.ends_with(".dat");
}

namespace {

template <typename T>
float decode(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return static_cast<float>(v);
}

bool hostIsBigEndian() {
  const uint16_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 0;
}

}  // namespace

VolumeData readRawVolume(const RawVolumeSpec& s, int maxDim) {
  checkVolumeDims(s.path, s.dims.x, s.dims.y, s.dims.z, maxDim);
  if (!std::filesystem::exists(s.path)) throw Error(s.path + ": volume file not found");
  const uint64_t count = uint64_t(s.dims.x) * s.dims.y * s.dims.z;
  const uint64_t need = count * voxelBytes(s.type);
  // The file's bytes and the float voxels live side by side while decoding.
  checkMemoryBudget(s.path, "reading " + std::to_string(count) + " voxels", need + count * 4);
  std::vector<unsigned char> bytes(need);

  unsigned char magic[2] = {0, 0};
  {
    std::ifstream f(s.path, std::ios::binary);
    f.read(reinterpret_cast<char*>(magic), 2);
  }
  const std::string dimsText = std::to_string(s.dims.x) + "x" + std::to_string(s.dims.y) + "x" +
                               std::to_string(s.dims.z) + " " +
                               voxelTypeNames()[static_cast<int>(s.type)];
  if (magic[0] == 0x1f && magic[1] == 0x8b) {
    gzFile gz = gzopen(s.path.c_str(), "rb");
    if (!gz) throw Error(s.path + ": cannot open");
    uint64_t skipped = 0;
    std::vector<unsigned char> skip(1 << 16);
    while (skipped < s.headerBytes) {
      const unsigned n =
          static_cast<unsigned>(std::min<uint64_t>(skip.size(), s.headerBytes - skipped));
      const int r = gzread(gz, skip.data(), n);
      if (r <= 0) break;
      skipped += r;
    }
    uint64_t got = 0;
    int err = Z_OK;
    while (got < need) {
      const unsigned n = static_cast<unsigned>(std::min<uint64_t>(1u << 30, need - got));
      const int r = gzread(gz, bytes.data() + got, n);
      if (r <= 0) {
        gzerror(gz, &err);
        break;
      }
      got += r;
    }
    unsigned char extra;
    const int more = got == need ? gzread(gz, &extra, 1) : 0;
    const char* msg = gzerror(gz, &err);
    const std::string zmsg = msg ? msg : "";
    gzclose(gz);
    if (err != Z_OK && err != Z_STREAM_END)
      throw Error(s.path + ": gzip data is corrupt or truncated (" + zmsg + ") after " +
                  std::to_string(got) + " of " + std::to_string(need) + " bytes");
    if (got < need)
      throw Error(s.path + ": truncated: holds " + std::to_string(got + skipped) +
                  " bytes uncompressed, but header " + std::to_string(s.headerBytes) + " + " +
                  dimsText + " needs " + std::to_string(need + s.headerBytes));
    if (more > 0)
      throw Error(s.path + ": holds more data than " + dimsText +
                  " needs: are the dims or the voxel type wrong?");
  } else {
    const uint64_t size = std::filesystem::file_size(s.path);
    if (size != need + s.headerBytes)
      throw Error(s.path + ": file has " + std::to_string(size) + " bytes, but header " +
                  std::to_string(s.headerBytes) + " + " + dimsText + " needs " +
                  std::to_string(need + s.headerBytes) +
                  (size < need + s.headerBytes ? " (truncated?)" : " (wrong dims or type?)"));
    std::ifstream f(s.path, std::ios::binary);
    f.seekg(static_cast<std::streamoff>(s.headerBytes));
    f.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(need));
    if (!f) throw Error(s.path + ": read failed");
  }

  VolumeData v;
  v.dims = s.dims;
  v.spacing = s.spacing;
  v.source = s.path;
  v.format = "raw";
  v.voxels.resize(count);
  const bool swap = s.bigEndian != hostIsBigEndian();
  const int b = voxelBytes(s.type);
  for (uint64_t i = 0; i < count; ++i) {
    const unsigned char* p = bytes.data() + i * b;
    switch (s.type) {
      case VoxelType::UInt8:
        v.voxels[i] = p[0];
        break;
      case VoxelType::Int8:
        v.voxels[i] = static_cast<int8_t>(p[0]);
        break;
      case VoxelType::UInt16:
        v.voxels[i] = decode<uint16_t>(p, swap);
        break;
      case VoxelType::Int16:
        v.voxels[i] = decode<int16_t>(p, swap);
        break;
      case VoxelType::UInt32:
        v.voxels[i] = decode<uint32_t>(p, swap);
        break;
      case VoxelType::Int32:
        v.voxels[i] = decode<int32_t>(p, swap);
        break;
      case VoxelType::Float32:
        v.voxels[i] = decode<float>(p, swap);
        break;
      case VoxelType::Float64:
        v.voxels[i] = decode<double>(p, swap);
        break;
    }
  }
  return v;
}

}  // namespace strata::io
