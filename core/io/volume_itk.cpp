// NIfTI, NRRD and MetaImage through ITK's ImageIO classes. The IO object is chosen by
// extension rather than ITK's factory, so which reader runs never depends on registration.
#include <itkImageIOBase.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <algorithm>
#include <filesystem>

#include "base/error.h"
#include "io/volume_io.h"

namespace strata::io {

bool volumeFormatsAvailable() {
  return true;
}

namespace {

itk::ImageIOBase::Pointer ioFor(const std::string& path) {
  std::string p = path;
  std::transform(p.begin(), p.end(), p.begin(), ::tolower);
  if (p.ends_with(".nii") || p.ends_with(".nii.gz")) return itk::NiftiImageIO::New().GetPointer();
  if (p.ends_with(".nrrd") || p.ends_with(".nhdr")) return itk::NrrdImageIO::New().GetPointer();
  if (p.ends_with(".mha") || p.ends_with(".mhd")) return itk::MetaImageIO::New().GetPointer();
  return nullptr;
}

template <typename T>
void convert(const std::vector<char>& buf, std::vector<float>& out) {
  const T* p = reinterpret_cast<const T*>(buf.data());
  for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(p[i]);
}

}  // namespace

VolumeData readVolumeFile(const std::string& path, int maxDim) {
  auto io = ioFor(path);
  if (!io)
    throw Error(path +
                ": unknown volume format (valid: .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd, "
                "or raw with dims and type given)");
  if (!std::filesystem::exists(path)) throw Error(path + ": volume file not found");
  VolumeData v;
  v.source = path;
  try {
    if (!io->CanReadFile(path.c_str()))
      throw Error(path + ": not a readable " + io->GetNameOfClass() + " file (bad header?)");
    io->SetFileName(path);
    io->ReadImageInformation();
    const unsigned nd = io->GetNumberOfDimensions();
    if (nd < 2 || nd > 4)
      throw Error(path + ": " + std::to_string(nd) + "-dimensional images are not volumes");
    int64_t d[3] = {1, 1, 1};
    double sp[3] = {1, 1, 1};
    for (unsigned i = 0; i < std::min(nd, 3u); ++i) {
      d[i] = static_cast<int64_t>(io->GetDimensions(i));
      sp[i] = io->GetSpacing(i);
    }
    if (nd == 4 && io->GetDimensions(3) > 1)
      throw Error(path + ": a time series (4D, " + std::to_string(io->GetDimensions(3)) +
                  " frames); strata reads one frame volumes");
    if (io->GetNumberOfComponents() != 1)
      throw Error(path + ": " + std::to_string(io->GetNumberOfComponents()) +
                  " components per voxel; strata reads scalar volumes");
    checkVolumeDims(path, d[0], d[1], d[2], maxDim);
    v.dims = {int(d[0]), int(d[1]), int(d[2])};
    for (int i = 0; i < 3; ++i) v.spacing[i] = sp[i] > 0 && std::isfinite(sp[i]) ? sp[i] : 1.0;
    const size_t count = size_t(d[0]) * d[1] * d[2];
    // ImageIO reads only its IO region, which is empty until set: ask for the whole volume.
    itk::ImageIORegion region(nd);
    for (unsigned i = 0; i < nd; ++i) {
      region.SetIndex(i, 0);
      region.SetSize(i, io->GetDimensions(i));
    }
    io->SetIORegion(region);
    std::vector<char> buf(io->GetImageSizeInBytes());
    io->Read(buf.data());
    v.voxels.resize(count);
    using C = itk::IOComponentEnum;
    switch (io->GetComponentType()) {
      case C::UCHAR:
        convert<uint8_t>(buf, v.voxels);
        break;
      case C::CHAR:
        convert<int8_t>(buf, v.voxels);
        break;
      case C::USHORT:
        convert<uint16_t>(buf, v.voxels);
        break;
      case C::SHORT:
        convert<int16_t>(buf, v.voxels);
        break;
      case C::UINT:
        convert<uint32_t>(buf, v.voxels);
        break;
      case C::INT:
        convert<int32_t>(buf, v.voxels);
        break;
      case C::FLOAT:
        convert<float>(buf, v.voxels);
        break;
      case C::DOUBLE:
        convert<double>(buf, v.voxels);
        break;
      default:
        throw Error(path + ": unsupported voxel type " +
                    itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType()) +
                    " (valid: 8/16/32-bit integers, float, double)");
    }
  } catch (const itk::ExceptionObject& e) {
    std::string what = e.GetDescription();
    while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
    throw Error(path + ": cannot read volume: " + what);
  }
  return v;
}

}  // namespace strata::io
