// NIfTI, NRRD and MetaImage through ITK's ImageIO classes, after strata's own header checks
// (volume_headers.h) have passed: ITK reads only files whose header and data size are known to
// agree, and whatever it says while reading is routed into strata's diagnostics. The IO object
// is chosen by extension rather than ITK's factory, so which reader runs never depends on
// registration.
#include <itkImageIOBase.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "base/error.h"
#include "io/itk_convert.h"
#include "io/itk_messages.h"
#include "io/volume_dicom.h"
#include "io/volume_headers.h"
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

std::string dimsText(const int64_t d[3]) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

VolumeData readVolumeFile(const std::string& path, const VolumeReadOptions& o) {
  auto io = ioFor(path);
  if (!io) {
    if (isDicomPath(path)) return readDicomVolume(path, o);
    throw Error(path +
                ": unknown volume format (valid: .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd, a "
                "DICOM folder or file, or raw with dims and type given)");
  }
  const VolumeHeader h = checkVolumeFile(path, {o.maxDim, o.spacingGiven});
  const bool rescaled = h.slope != 1 || h.intercept != 0;
  // ITK's buffer (float when it rescales) and strata's float copy, side by side.
  checkMemoryBudget(path, "reading " + std::to_string(h.voxelCount()) + " voxels",
                    h.voxelCount() * (rescaled ? 4 : voxelBytes(h.type)) + h.voxelCount() * 4);
  VolumeData v;
  v.source = path;
  v.format = h.format;
  v.slope = h.slope;
  v.intercept = h.intercept;
  v.warnings = h.warnings;
  ItkMessageScope messages;
  try {
    if (!io->CanReadFile(path.c_str()))
      throw Error(path + ": ITK's " + io->GetNameOfClass() + " does not recognize the file");
    io->SetFileName(path);
    io->ReadImageInformation();
    for (auto& w : checkItkMessages(messages, path)) v.warnings.push_back(w);
    if (h.itkMustNotScale) {
      // ITK 5.2 turns a scl_slope of 0 (niftilib's for NaN and ±Inf too) into 1 and adds
      // scl_inter, in float; strata reads such a file unscaled, so ITK must copy the stored
      // values as they are (undoing its addition afterwards would round float voxels).
      auto* nifti = dynamic_cast<itk::NiftiImageIO*>(io.GetPointer());
      if (!nifti) throw Error(path + ": NIfTI scaling rules for a reader that is not NIfTI's");
      nifti->SetRescaleSlope(1);
      nifti->SetRescaleIntercept(0);
      io->SetComponentType(itkComponentOf(h.type));
    }
    const unsigned nd = io->GetNumberOfDimensions();
    int64_t d[3] = {1, 1, 1};
    double sp[3] = {1, 1, 1};
    for (unsigned i = 0; i < std::min(nd, 3u); ++i) {
      d[i] = static_cast<int64_t>(io->GetDimensions(i));
      sp[i] = io->GetSpacing(i);
    }
    if (io->GetNumberOfComponents() != 1)
      throw Error(path + ": " + std::to_string(io->GetNumberOfComponents()) +
                  " components per voxel; strata reads scalar volumes");
    // ITK must read what strata checked; if the two disagree, neither can be trusted.
    for (unsigned i = 3; i < nd; ++i)
      if (io->GetDimensions(i) > 1)
        throw Error(path + ": ITK reads " + std::to_string(nd) + " dimensions, the header 3");
    if (d[0] != h.dims[0] || d[1] != h.dims[1] || d[2] != h.dims[2])
      throw Error(path + ": ITK reads dimensions " + dimsText(d) + ", but the header says " +
                  dimsText(h.dims));
    const auto type = io->GetComponentType();
    if (!(rescaled ? type == itk::IOComponentEnum::FLOAT || type == itk::IOComponentEnum::DOUBLE
                   : itkTypeIs(type, h.type)))
      throw Error(path + ": ITK reads voxels of type " +
                  itk::ImageIOBase::GetComponentTypeAsString(type) + ", but the header says " +
                  voxelTypeNames()[int(h.type)] + (rescaled ? " rescaled to float" : ""));
    checkVolumeDims(path, d[0], d[1], d[2], o.maxDim);
    v.dims = {int(d[0]), int(d[1]), int(d[2])};
    for (int i = 0; i < 3; ++i)
      v.spacing[i] = sp[i] > 0 && std::isfinite(sp[i]) ? sp[i] : h.spacing[i];
    for (int axis = 0; axis < int(std::min(nd, 3u)); ++axis) {
      const std::vector<double> dir = io->GetDirection(axis);
      for (int i = 0; i < 3 && i < int(dir.size()); ++i) v.direction[axis][i] = dir[i];
    }
    v.hasDirection = true;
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
    for (auto& w : checkItkMessages(messages, path)) v.warnings.push_back(w);
    v.voxels.resize(count);
    convertItkVoxels(type, buf.data(), count, v.voxels.data(), path);
    // NaN must stay NaN (the window's low end), as in every other format, not become 0. Only a
    // voxel that niftilib's 0 became (after ITK's scaling: the intercept) can be one.
    if (h.format == "NIfTI-1" &&
        std::find(v.voxels.begin(), v.voxels.end(), float(h.intercept)) != v.voxels.end())
      restoreNonFiniteNiftiVoxels(h, v.voxels);
  } catch (const itk::ExceptionObject& e) {
    std::string what = e.GetDescription();
    while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
    // What ITK said before it gave up is usually the better reason.
    for (const auto& m : messages.take())
      if (m.error || classifyItkMessage(m.text) == ItkSeverity::Error) what = m.text;
    throw Error(path + ": cannot read volume: " + what);
  }
  return v;
}

}  // namespace strata::io
