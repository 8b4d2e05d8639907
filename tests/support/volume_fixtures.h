#pragma once
// Volume files the tests make themselves, byte by byte from the formats' definitions (not
// through the readers under test): NIfTI-1 headers with any field set wrong, gzip streams cut
// or corrupted, and DICOM slices (explicit VR little endian, one file per slice).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace strata::test {

using Bytes = std::vector<unsigned char>;

Bytes readBytes(const std::string& path);
void writeBytes(const std::string& path, const Bytes& b);
Bytes gzipBytes(const Bytes& raw);  // one gzip member, with its CRC-32 and length trailer

// A NIfTI-1 single file ("n+1"): 348-byte header, 4 bytes of extension flag, then the voxels.
struct Nifti {
  int16_t ndim = 3;
  std::array<int16_t, 7> dim{4, 3, 2, 1, 1, 1, 1};
  int16_t datatype = 4, bitpix = 16;  // int16
  std::array<float, 3> pixdim{1, 1, 2};
  float voxOffset = 352;
  float sclSlope = 1, sclInter = 0;
  std::string magic = std::string("n+1\0", 4);
  int16_t sformCode = 0, qformCode = 0;
  // srow_x, srow_y, srow_z: voxel (i, j, k, 1) → RAS millimetres, used when sformCode > 0.
  std::array<float, 12> srow{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2, 0};
  bool bigEndian = false;
  int32_t sizeofHdr = 348;
  Bytes data;  // voxels as stored

  // int16 voxels i * 10 - 100 for every voxel of dim[0..2].
  static Nifti ramp();
  Bytes bytes() const;
};

// One DICOM slice: CT Image Storage, 16-bit signed, MONOCHROME2.
struct DicomSlice {
  std::string seriesUid = "1.2.826.0.1.3680043.2.1125.1.1";
  std::string sopUid;  // made from the series UID and the instance number when empty
  int seriesNumber = 1;
  std::string description = "axial";
  int instance = 1;
  int rows = 6, cols = 5;
  int frames = 1;                           // > 1: a multi-frame file
  std::array<double, 3> position{0, 0, 0};  // Image Position (Patient), mm
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  std::array<double, 2> pixelSpacing{0.5, 0.75};  // row spacing, column spacing
  double slope = 1, intercept = 0;
  std::string transferSyntax = "1.2.840.10008.1.2.1";  // explicit VR little endian
  std::vector<int16_t> pixels;                         // rows × cols × frames, row by row

  Bytes bytes() const;
};

}  // namespace strata::test
