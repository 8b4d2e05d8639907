#pragma once
// ITK component types to strata's float voxels. Internal to the ITK readers of core/io.
#include <itkImageIOBase.h>

#include <cstring>
#include <string>
#include <vector>

#include "base/error.h"
#include "io/volume_io.h"

namespace strata::io {

template <typename T>
void convertVoxels(const char* buf, size_t count, float* out) {
  for (size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, buf + i * sizeof(T), sizeof(T));
    out[i] = static_cast<float>(v);
  }
}

// Throws Error naming `path` for a component type strata does not read.
inline void convertItkVoxels(itk::IOComponentEnum type, const char* buf, size_t count, float* out,
                             const std::string& path) {
  using C = itk::IOComponentEnum;
  switch (type) {
    case C::UCHAR:
      return convertVoxels<uint8_t>(buf, count, out);
    case C::CHAR:
      return convertVoxels<int8_t>(buf, count, out);
    case C::USHORT:
      return convertVoxels<uint16_t>(buf, count, out);
    case C::SHORT:
      return convertVoxels<int16_t>(buf, count, out);
    case C::UINT:
      return convertVoxels<uint32_t>(buf, count, out);
    case C::INT:
      return convertVoxels<int32_t>(buf, count, out);
    case C::FLOAT:
      return convertVoxels<float>(buf, count, out);
    case C::DOUBLE:
      return convertVoxels<double>(buf, count, out);
    default:
      throw Error(path + ": unsupported voxel type " +
                  itk::ImageIOBase::GetComponentTypeAsString(type) +
                  " (valid: 8/16/32-bit integers, float, double)");
  }
}

inline itk::IOComponentEnum itkComponentOf(VoxelType t) {
  using C = itk::IOComponentEnum;
  switch (t) {
    case VoxelType::UInt8:
      return C::UCHAR;
    case VoxelType::Int8:
      return C::CHAR;
    case VoxelType::UInt16:
      return C::USHORT;
    case VoxelType::Int16:
      return C::SHORT;
    case VoxelType::UInt32:
      return C::UINT;
    case VoxelType::Int32:
      return C::INT;
    case VoxelType::Float32:
      return C::FLOAT;
    case VoxelType::Float64:
      return C::DOUBLE;
  }
  return C::UNKNOWNCOMPONENTTYPE;
}

inline bool itkTypeIs(itk::IOComponentEnum c, VoxelType t) {
  return c == itkComponentOf(t);
}

}  // namespace strata::io
