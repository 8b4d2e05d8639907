#pragma once
// Volume readers. Raw data is read here (dims, voxel type, byte order come from the graph);
// NIfTI, NRRD and MetaImage go through ITK's readers. Everything returns raw voxel values
// as float, x fastest, then y, then z.
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace strata::io {

struct VolumeData {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};
  std::vector<float> voxels;
  std::string source;
};

enum class VoxelType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };
const std::vector<std::string>& voxelTypeNames();  // "uint8", ... in enum order
int voxelBytes(VoxelType t);

struct RawVolumeSpec {
  std::string path;
  glm::ivec3 dims{0};
  VoxelType type = VoxelType::UInt8;
  bool bigEndian = false;
  glm::dvec3 spacing{1.0};
  uint64_t headerBytes = 0;  // skipped before the voxels
};

// Refuses dims that are not positive, whose product overflows, or that exceed `maxDim` (the
// GL 3D texture limit) before any data is read. Throws Error naming the file.
void checkVolumeDims(const std::string& path, int64_t x, int64_t y, int64_t z, int maxDim);

// Plain or gzip-compressed (detected by its magic bytes). The size must match exactly.
VolumeData readRawVolume(const RawVolumeSpec& spec, int maxDim);

// By extension: .nii .nii.gz .nrrd .nhdr .mha .mhd. Throws Error.
VolumeData readVolumeFile(const std::string& path, int maxDim);
bool volumeFormatsAvailable();
bool isRawPath(const std::string& path);  // .raw, .raw.gz, .bin, .dat (+ .gz)

}  // namespace strata::io
