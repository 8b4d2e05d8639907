#pragma once
// Strict header checks, one place per format (nifti_header.cpp, nrrd_header.cpp,
// metaimage_header.cpp), run before ITK or anything else reads a voxel: every field a header
// allows checking is checked, and the voxel data the header promises must be there — plain
// files by their size before reading, compressed ones by a complete stream whose trailer (CRC
// and length) agrees. No ITK here: the lean build, `strata validate` and the fuzzer use it.
// Every message starts with the file's path and says what is wrong.
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "io/volume_io.h"

namespace strata::io {

enum class DataEncoding { Raw, Gzip, Zlib, Ascii, Hex };

// What a header promises: enough to know how many bytes of voxels must follow, and where.
struct VolumeHeader {
  std::string format;  // "NIfTI-1", "NRRD", "MetaImage"
  int64_t dims[3] = {1, 1, 1};
  VoxelType type = VoxelType::UInt8;
  bool bigEndian = false;
  glm::dvec3 spacing{1.0};
  DataEncoding encoding = DataEncoding::Raw;
  std::string dataFile;    // where the voxels are: the header's own file or a detached one
  int64_t dataOffset = 0;  // bytes before the voxels (after decompression); -1: the file's tail
  int64_t lineSkip = 0;    // NRRD: text lines skipped in the data file before anything else
  uint64_t compressedBytes = 0;       // MetaImage CompressedDataSize; 0 when not given
  double slope = 1, intercept = 0;    // value = slope · stored + intercept (NIfTI scl_*)
  std::vector<std::string> warnings;  // sound data, but the user should know
  // NIfTI with scl_slope 0, NaN or ±Inf: strata reads the stored values unscaled, but ITK 5.2
  // would add scl_inter (and return float), so its reader must be told not to scale.
  bool itkMustNotScale = false;

  uint64_t voxelCount() const { return uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]); }
  uint64_t dataBytes() const { return voxelCount() * uint64_t(voxelBytes(type)); }
};

struct HeaderCheckOptions {
  int maxDim = 0;             // largest 3D texture side (0: 2^20, no GL known)
  bool spacingGiven = false;  // the graph sets 'spacing': the header's may be missing or bad
};

// Pure parsers of a header's bytes. `path` names the file in messages; detached data files
// resolve against its folder. `headerEnd` receives where attached data starts (NRRD, .mha).
// They check the fields against each other, never the file system. Throw Error.
VolumeHeader parseNiftiHeader(const unsigned char* bytes, size_t n, const std::string& path,
                              const HeaderCheckOptions& o);
VolumeHeader parseNrrdHeader(std::string_view text, const std::string& path,
                             const HeaderCheckOptions& o, size_t& headerEnd);
VolumeHeader parseMetaImageHeader(std::string_view text, const std::string& path,
                                  const HeaderCheckOptions& o, size_t& headerEnd);

// A whole compressed stream, inflated in chunks (no allocation beyond a small buffer): gzip
// (several members allowed; each member's CRC-32 and length are checked by zlib) or zlib
// (its Adler-32). `read` fills up to n bytes and returns how many (0 at the end).
struct StreamCheck {
  uint64_t uncompressed = 0;
  std::string head;            // the first `keep` uncompressed bytes
  uint64_t trailingBytes = 0;  // bytes after the last complete stream (not gzip)
};
StreamCheck inflateStream(const std::function<size_t(unsigned char*, size_t)>& read,
                          DataEncoding encoding, const std::string& path, size_t keep,
                          uint64_t limit);

// niftilib (ITK's NIfTI reader) sets every NaN and ±Inf float voxel to 0 as it reads, silently.
// This reads a float NIfTI's stored voxels again (plain or gzip, streamed) and puts each one that
// is not finite back into `voxels`, scaled as `h` says; other types are left alone. Returns how
// many it put back. Throws Error naming the file.
uint64_t restoreNonFiniteNiftiVoxels(const VolumeHeader& h, std::vector<float>& voxels);

// Reads the header of a NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or MetaImage (.mha, .mhd)
// file, parses it, and checks the voxel data against it. Throws Error naming the file.
VolumeHeader checkVolumeFile(const std::string& path, const HeaderCheckOptions& o);

// What ITK said while reading (its output window, or its libraries' std::cerr): is it a
// warning about sound data, or does it mean the voxels cannot be trusted? docs/graph-files.md's
// table lists the cases. `text` has ITK's file/line prefix removed.
enum class ItkSeverity { Warning, Error };
ItkSeverity classifyItkMessage(const std::string& text);

// The memory strata lets one volume, image or resample take on the host: STRATA_MEMORY_BUDGET_MB
// when set, else half the machine's memory (llvmpipe cannot report its own). Throws Error
// "PATH: WHAT needs N MiB, more than the memory budget of M MiB" before anything is allocated.
uint64_t memoryBudgetBytes();
void checkMemoryBudget(const std::string& path, const std::string& what, uint64_t bytes);

}  // namespace strata::io

namespace strata::io {

// DICOM, the parts that need no GDCM (dicom_meta.cpp): the transfer syntax from a file's meta
// group, its name, and the slice positions of a series checked for even spacing.
std::string dicomTransferSyntax(const std::string& path);  // "" when there is none
std::string transferSyntaxName(const std::string& uid);    // "JPEG 2000", or the UID itself
// Slices at `positions` (mm along the slice normal, sorted increasing; `names` label them in
// messages) must be evenly spaced: each gap within kSliceSpacingTolerance of the median gap.
// Returns the median gap. Throws Error naming `path` for duplicates, missing slices (a gap of
// about k medians) or spacing that varies.
constexpr double kSliceSpacingTolerance = 0.01;  // relative, plus 1 µm
double checkSliceSpacing(const std::string& path, const std::vector<double>& positions,
                         const std::vector<std::string>& names);

}  // namespace strata::io
