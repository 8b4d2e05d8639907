// NIfTI-1 (.nii, .nii.gz): the 348-byte header, checked field by field before ITK sees it.
// Offsets and meanings: nifti1.h (NIfTI Data Format Working Group).
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "base/error.h"
#include "io/volume_headers.h"

namespace strata::io {

namespace {

constexpr size_t kHeaderBytes = 348;

struct Reader {
  const unsigned char* b;
  bool swap;
  template <typename T>
  T at(size_t offset) const {
    unsigned char tmp[sizeof(T)];
    std::memcpy(tmp, b + offset, sizeof(T));
    if (swap)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(tmp[i], tmp[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, tmp, sizeof(T));
    return v;
  }
};

struct DataType {
  int code;
  const char* name;
  int bits;
  bool supported;
  VoxelType type;
};

// nifti1.h's NIFTI_TYPE_* codes.
const DataType kTypes[] = {
    {2, "uint8", 8, true, VoxelType::UInt8},
    {4, "int16", 16, true, VoxelType::Int16},
    {8, "int32", 32, true, VoxelType::Int32},
    {16, "float32", 32, true, VoxelType::Float32},
    {64, "float64", 64, true, VoxelType::Float64},
    {256, "int8", 8, true, VoxelType::Int8},
    {512, "uint16", 16, true, VoxelType::UInt16},
    {768, "uint32", 32, true, VoxelType::UInt32},
    {1, "binary", 1, false, {}},
    {32, "complex64", 64, false, {}},
    {128, "rgb24", 24, false, {}},
    {1024, "int64", 64, false, {}},
    {1280, "uint64", 64, false, {}},
    {1536, "float128", 128, false, {}},
    {1792, "complex128", 128, false, {}},
    {2048, "complex256", 256, false, {}},
    {2304, "rgba32", 32, false, {}},
};

std::string num(double x) {
  std::ostringstream s;
  s.precision(9);
  s << x;
  return s.str();
}

}  // namespace

VolumeHeader parseNiftiHeader(const unsigned char* bytes, size_t n, const std::string& path,
                              const HeaderCheckOptions& o) {
  auto fail = [&](const std::string& what) -> VolumeHeader { throw Error(path + ": " + what); };
  if (n < kHeaderBytes)
    fail("too short for a NIfTI-1 header: " + std::to_string(n) + " of " +
         std::to_string(kHeaderBytes) + " bytes (cut off?)");
  VolumeHeader h;
  h.format = "NIfTI-1";
  h.dataFile = path;
  // sizeof_hdr is 348 in the file's byte order: that is how NIfTI says which order it is.
  Reader r{bytes, false};
  int32_t size = r.at<int32_t>(0);
  if (size != 348) {
    r.swap = true;
    size = r.at<int32_t>(0);
    if (size != 348) {
      r.swap = false;
      const int32_t native = r.at<int32_t>(0);
      if (native == 540 || r.at<int32_t>(0) == 540)
        fail(
            "a NIfTI-2 header (sizeof_hdr 540); this ITK reads NIfTI-1 only (convert it, e.g. "
            "with nifti_tool -convert2nifti1)");
      fail("not a NIfTI-1 file: sizeof_hdr is " + std::to_string(native) +
           " in either byte order (must be 348)");
    }
  }
  {
    const bool little = [] {
      const uint16_t one = 1;
      unsigned char c;
      std::memcpy(&c, &one, 1);
      return c == 1;
    }();
    h.bigEndian = little == r.swap;
  }
  const char* magic = reinterpret_cast<const char*>(bytes + 344);
  if (std::memcmp(magic, "n+1\0", 4) != 0) {
    if (std::memcmp(magic, "ni1\0", 4) == 0)
      fail("its magic 'ni1' says the voxels are in a separate .img file, but this is a " +
           std::string(".nii (single-file NIfTI has magic 'n+1')"));
    fail(
        "has no NIfTI magic ('n+1' at byte 344): it is an Analyze 7.5 header, whose "
        "orientation, scaling and voxel offset strata cannot trust (convert it to NIfTI)");
  }

  const int16_t ndim = r.at<int16_t>(40);
  if (ndim < 1 || ndim > 7)
    fail("dim[0] (the number of dimensions) is " + std::to_string(ndim) + ", must be 1 to 7");
  int64_t dim[8] = {ndim, 1, 1, 1, 1, 1, 1, 1};
  for (int i = 1; i <= ndim; ++i) {
    dim[i] = r.at<int16_t>(40 + 2 * i);
    if (dim[i] < 1)
      fail("dim[" + std::to_string(i) + "] is " + std::to_string(dim[i]) +
           " (every dimension must be at least 1)");
  }
  if (dim[4] > 1)
    fail("a time series (dim[4] = " + std::to_string(dim[4]) + " frames); strata reads one-frame " +
         "volumes");
  for (int i = 5; i <= 7; ++i)
    if (dim[i] > 1)
      fail("dim[" + std::to_string(i) + "] = " + std::to_string(dim[i]) +
           ": several values per voxel; strata reads scalar volumes");
  for (int i = 0; i < 3; ++i) h.dims[i] = dim[i + 1];
  checkVolumeDims(path, h.dims[0], h.dims[1], h.dims[2], o.maxDim);

  const int16_t datatype = r.at<int16_t>(70);
  const int16_t bitpix = r.at<int16_t>(72);
  const DataType* t = nullptr;
  for (const auto& c : kTypes)
    if (c.code == datatype) t = &c;
  if (!t) fail("unknown datatype code " + std::to_string(datatype));
  if (!t->supported)
    fail("unsupported voxel type " + std::string(t->name) + " (datatype " +
         std::to_string(datatype) + "; valid: 8/16/32-bit integers, float32, float64)");
  if (bitpix != t->bits)
    fail("bitpix is " + std::to_string(bitpix) + ", but datatype " + std::to_string(datatype) +
         " (" + t->name + ") has " + std::to_string(t->bits) + " bits per voxel");
  h.type = t->type;

  for (int i = 0; i < 3; ++i) {
    const float s = r.at<float>(76 + 4 * (i + 1));
    // ITK takes the magnitude; a negative pixdim only flips an axis ITK ignores for spacing.
    if (std::isfinite(s) && s != 0) {
      h.spacing[i] = std::abs(double(s));
    } else if (!o.spacingGiven) {
      fail("pixdim[" + std::to_string(i + 1) + "] (the voxel size) is " + num(s) +
           "; give 'spacing: [x, y, z]' in the graph if the file's is wrong");
    }
  }

  const float voxOffset = r.at<float>(108);
  if (!std::isfinite(voxOffset) || voxOffset < float(kHeaderBytes) ||
      voxOffset != std::floor(voxOffset) || voxOffset > 1e15f)
    fail("vox_offset " + num(voxOffset) + " is not a whole number of bytes at or after the " +
         "348-byte header");
  h.dataOffset = int64_t(voxOffset);

  const float slope = r.at<float>(112), inter = r.at<float>(116);
  // nifti1.h scales only when scl_slope is non-zero; niftilib (FIXED_FLOAT turns a non-finite
  // slope into 0) and nibabel read a slope of 0, NaN or ±Inf as no scaling at all, the
  // intercept ignored. ITK 5.2 would still add scl_inter then: volume_itk.cpp tells it not to.
  if (slope != 0 && std::isfinite(slope)) {
    if (!std::isfinite(inter))
      fail("scl_inter is " + num(inter) + " (must be a finite number when scl_slope is " +
           num(slope) + ")");
    h.slope = slope;
    h.intercept = inter;
  } else {
    h.itkMustNotScale = true;
    if (!std::isfinite(slope))
      h.warnings.push_back(path + ": scl_slope is " + num(slope) +
                           ": read as no scaling, as niftilib and nibabel do" +
                           (inter != 0 ? " (scl_inter " + num(inter) + " ignored)" : ""));
    else if (inter != 0)
      h.warnings.push_back(path + ": scl_slope is 0 with scl_inter " + num(inter) +
                           ": read as no scaling (the intercept ignored), as nifti1.h says and " +
                           "niftilib and nibabel do");
  }
  return h;
}

uint64_t restoreNonFiniteNiftiVoxels(const VolumeHeader& h, std::vector<float>& voxels) {
  if (h.type != VoxelType::Float32 && h.type != VoxelType::Float64) return 0;
  const std::string& path = h.dataFile;
  // gzread reads a plain file as it is, so one loop serves .nii and .nii.gz.
  gzFile gz = gzopen(path.c_str(), "rb");
  if (!gz) throw Error(path + ": cannot open");
  const int b = voxelBytes(h.type);
  const bool little = [] {
    const uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 1;
  }();
  const bool swap = h.bigEndian == little;
  std::vector<unsigned char> chunk(size_t(1) << 20);
  auto read = [&](uint64_t n) {
    const int r = gzread(gz, chunk.data(), unsigned(n));
    if (r != int(n)) {
      gzclose(gz);
      throw Error(path +
                  ": cannot read the voxel data again (for its NaN and ±Inf, which niftilib "
                  "sets to 0)");
    }
  };
  for (uint64_t skipped = 0; skipped < uint64_t(h.dataOffset);) {
    const uint64_t n = std::min<uint64_t>(chunk.size(), uint64_t(h.dataOffset) - skipped);
    read(n);
    skipped += n;
  }
  uint64_t restored = 0;
  const uint64_t count = std::min<uint64_t>(h.voxelCount(), voxels.size());
  for (uint64_t at = 0; at < count;) {
    const uint64_t n = std::min<uint64_t>(chunk.size() / b, count - at);
    read(n * b);
    for (uint64_t i = 0; i < n; ++i) {
      unsigned char* p = chunk.data() + i * b;
      if (swap) std::reverse(p, p + b);
      double x;
      if (b == 4) {
        float f;
        std::memcpy(&f, p, 4);
        x = f;
      } else {
        std::memcpy(&x, p, 8);
      }
      if (!std::isfinite(x)) {
        voxels[at + i] = float(h.slope * x + h.intercept);
        ++restored;
      }
    }
    at += n;
  }
  gzclose(gz);
  return restored;
}

}  // namespace strata::io
