#pragma once
// Volume readers. Raw data is read here (dims, voxel type, byte order come from the graph);
// NIfTI, NRRD, MetaImage and DICOM go through ITK's readers, after strata's own header checks
// (volume_headers.h). Everything returns voxel values as float (rescaled where the format says:
// NIfTI scl_slope/scl_inter, DICOM Rescale Slope/Intercept), x fastest, then y, then z.
//
// One orientation rule for every format: voxel axes as stored — columns, rows, slices in
// increasing position (DICOM slices are sorted so) — never resampled or flipped to a standard
// orientation. Where the file says where its axes point, `direction` carries it into the render
// report and the EXR header, so nothing is reoriented silently.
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
  std::string format;  // "NIfTI-1", "NRRD", "MetaImage", "DICOM", "raw"
  // Columns: the patient-space direction (ITK's LPS: +x left, +y posterior, +z superior) each
  // voxel axis increases along. Only meaningful when hasDirection.
  glm::dmat3 direction{1.0};
  bool hasDirection = false;
  double slope = 1, intercept = 0;    // the rescale applied (value = slope · stored + intercept)
  std::string series;                 // DICOM: "UID (number N, 'description')"
  std::vector<std::string> warnings;  // sound data, but said while reading ("FILE: what")
};

// "RAS" for a volume whose x, y, z axes point right, anterior, superior: the patient
// direction each axis is closest to. "" without a direction.
std::string orientationCode(const VolumeData& v);
// "1 0 0 0 1 0 0 0 1": the direction's columns (x axis first), for headers and reports.
std::string directionText(const VolumeData& v);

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

struct VolumeReadOptions {
  int maxDim = 0;             // largest 3D texture side; 0 when no GL is known (validate)
  bool spacingGiven = false;  // the graph overrides the file's spacing
  std::string series;         // DICOM: the series of a folder to read (UID, number or description)
};

// By extension: .nii .nii.gz .nrrd .nhdr .mha .mhd; DICOM for a folder or a file recognized by
// its content (DICOM files often have no extension). Throws Error naming the file.
VolumeData readVolumeFile(const std::string& path, const VolumeReadOptions& options);
bool volumeFormatsAvailable();
// A folder, or a file with DICOM's "DICM" at byte 128.
bool isDicomPath(const std::string& path);
bool isRawPath(const std::string& path);  // .raw, .raw.gz, .bin, .dat (+ .gz)

}  // namespace strata::io
