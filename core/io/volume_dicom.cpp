// DICOM series through ITK's GDCM IO: GDCMSeriesFileNames groups a folder's files by
// SeriesInstanceUID; each slice is then read on its own (GDCMImageIO applies its Rescale Slope
// and Intercept) and strata checks what ITK's series reader would only warn about: equal slice
// sizes and orientation, even spacing, no missing slices.
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "base/error.h"
#include "io/header_text.h"
#include "io/itk_convert.h"
#include "io/itk_messages.h"
#include "io/volume_dicom.h"
#include "io/volume_headers.h"

namespace strata::io {

namespace {

std::string tag(itk::GDCMImageIO& io, const char* t) {
  std::string v;
  if (!io.GetValueFromTag(t, v)) return "";
  return text::trim(v);
}

struct Slice {
  std::string file;
  int64_t cols = 0, rows = 0, frames = 1;
  glm::dvec3 origin{0}, rowDir{1, 0, 0}, colDir{0, 1, 0};
  glm::dvec3 spacing{1};
  double position = 0;  // along the normal
  std::string name;     // "IM0042 (instance 42)"
};

// What GDCM cannot decode gets its transfer syntax named: that is what the user can change.
[[noreturn]] void failRead(const std::string& file, const std::string& why) {
  const std::string ts = dicomTransferSyntax(file);
  throw Error(file + ": GDCM cannot read this DICOM file" +
              (ts.empty() ? std::string() : " (transfer syntax " + transferSyntaxName(ts) + ")") +
              ": " + why);
}

itk::GDCMImageIO::Pointer openSlice(const std::string& file, ItkMessageScope& messages,
                                    std::vector<std::string>& warnings) {
  auto io = itk::GDCMImageIO::New();
  try {
    if (!io->CanReadFile(file.c_str())) failRead(file, "not a DICOM file GDCM recognizes");
    io->SetFileName(file);
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    failRead(file, text::trim(e.GetDescription()));
  }
  for (auto& w : checkItkMessages(messages, file)) warnings.push_back(w);
  return io;
}

}  // namespace

std::string DicomSeries::label() const {
  std::string l = uid;
  std::string extra;
  if (!number.empty()) extra = "number " + number;
  if (!description.empty()) extra += (extra.empty() ? "'" : ", '") + description + "'";
  return extra.empty() ? l : l + " (" + extra + ")";
}

std::vector<DicomSeries> listDicomSeries(const std::string& folder) {
  ItkMessageScope messages;
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(false);  // by SeriesInstanceUID alone; sizes are checked below
  names->SetRecursive(false);
  std::vector<DicomSeries> out;
  try {
    names->SetInputDirectory(folder);
    for (const auto& uid : names->GetSeriesUIDs()) {
      DicomSeries s;
      s.uid = uid;
      s.files = names->GetFileNames(uid);
      if (s.files.empty()) continue;
      auto io = itk::GDCMImageIO::New();
      io->SetFileName(s.files.front());
      try {
        io->ReadImageInformation();
        s.number = tag(*io, "0020|0011");
        s.description = tag(*io, "0008|103e");
      } catch (const itk::ExceptionObject&) {
        // Its reading error comes when the series is read; the listing needs only the UID.
      }
      out.push_back(std::move(s));
    }
  } catch (const itk::ExceptionObject& e) {
    throw Error(folder + ": cannot scan for DICOM files: " + text::trim(e.GetDescription()));
  }
  messages.take();  // GDCM's notes about files that are not DICOM do not concern the series
  if (out.empty()) {
    // DICOM files GDCM would not list (a transfer syntax it cannot decode, say): say why.
    std::vector<std::string> dicom;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(folder, ec))
      if (e.is_regular_file(ec) && isDicomPath(e.path().string()))
        dicom.push_back(e.path().string());
    std::sort(dicom.begin(), dicom.end());
    if (!dicom.empty()) {
      std::vector<std::string> warnings;
      ItkMessageScope inner;
      openSlice(dicom.front(), inner, warnings);  // throws with the file's transfer syntax
      throw Error(folder + ": holds " + std::to_string(dicom.size()) +
                  " DICOM files, but GDCM groups none of them into a series");
    }
    throw Error(folder + ": no DICOM series in this folder");
  }
  return out;
}

VolumeData readDicomVolume(const std::string& path, const VolumeReadOptions& o) {
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(path, ec);
  const std::string dir = folder ? path : std::filesystem::path(path).parent_path().string();
  const std::vector<DicomSeries> all = listDicomSeries(dir.empty() ? "." : dir);
  auto list = [&] {
    std::string l;
    for (const auto& s : all)
      l += "\n  " + s.label() + ", " + std::to_string(s.files.size()) + " files";
    return l;
  };
  const DicomSeries* chosen = nullptr;
  if (!o.series.empty()) {
    std::vector<const DicomSeries*> hits;
    for (const auto& s : all)
      if (s.uid == o.series || s.number == o.series ||
          text::lower(s.description) == text::lower(o.series))
        hits.push_back(&s);
    if (hits.empty())
      throw Error(path + ": no DICOM series '" + o.series + "' (by UID, number or description); " +
                  "the folder holds:" + list());
    if (hits.size() > 1)
      throw Error(path + ": 'series: " + o.series + "' matches " + std::to_string(hits.size()) +
                  " series; pick one by UID:" + list());
    chosen = hits.front();
  } else if (!folder) {
    const auto want = std::filesystem::weakly_canonical(path, ec);
    for (const auto& s : all)
      for (const auto& f : s.files)
        if (std::filesystem::weakly_canonical(f, ec) == want) chosen = &s;
    if (!chosen) throw Error(path + ": GDCM does not list this file in any series of its folder");
  } else if (all.size() > 1) {
    throw Error(path + ": holds " + std::to_string(all.size()) +
                " DICOM series; pick one with 'series:' (UID, number or description):" + list());
  } else {
    chosen = &all.front();
  }

  VolumeData v;
  v.source = path;
  v.format = "DICOM";
  v.series = chosen->label();
  ItkMessageScope messages;
  // First every header: sizes, orientation and positions are checked before any pixel is read.
  std::vector<Slice> slices;
  std::vector<itk::GDCMImageIO::Pointer> ios;
  for (const auto& f : chosen->files) {
    auto io = openSlice(f, messages, v.warnings);
    Slice s;
    s.file = f;
    s.cols = int64_t(io->GetDimensions(0));
    s.rows = io->GetNumberOfDimensions() > 1 ? int64_t(io->GetDimensions(1)) : 1;
    s.frames = io->GetNumberOfDimensions() > 2 ? int64_t(io->GetDimensions(2)) : 1;
    for (int i = 0; i < 3 && i < int(io->GetNumberOfDimensions()); ++i) {
      s.origin[i] = io->GetOrigin(i);
      s.spacing[i] = io->GetSpacing(i);
    }
    const auto r = io->GetDirection(0), c = io->GetDirection(1);
    for (int i = 0; i < 3; ++i) {
      s.rowDir[i] = r.size() > size_t(i) ? r[i] : 0;
      s.colDir[i] = c.size() > size_t(i) ? c[i] : 0;
    }
    const std::string instance = tag(*io, "0020|0013");
    s.name = std::filesystem::path(f).filename().string() +
             (instance.empty() ? "" : " (instance " + instance + ")");
    if (io->GetNumberOfComponents() != 1)
      throw Error(f + ": " + std::to_string(io->GetNumberOfComponents()) +
                  " samples per pixel (colour); strata reads scalar volumes");
    slices.push_back(s);
    ios.push_back(io);
  }
  const Slice& first = slices.front();
  if (slices.size() > 1)
    for (const auto& s : slices) {
      if (s.frames > 1)
        throw Error(s.file + ": a multi-frame file (" + std::to_string(s.frames) +
                    " frames) in a series of " + std::to_string(slices.size()) +
                    " files; strata reads either one multi-frame file or single-frame slices");
      if (s.cols != first.cols || s.rows != first.rows)
        throw Error(path + ": slices of different sizes in series " + chosen->uid + ": " +
                    first.name + " is " + std::to_string(first.cols) + "x" +
                    std::to_string(first.rows) + ", " + s.name + " is " + std::to_string(s.cols) +
                    "x" + std::to_string(s.rows));
      if (glm::length(s.rowDir - first.rowDir) > 1e-4 ||
          glm::length(s.colDir - first.colDir) > 1e-4)
        throw Error(path + ": slices of different orientation in series " + chosen->uid + ": " +
                    first.name + " and " + s.name + " (Image Orientation (Patient) differs)");
      if (std::abs(s.spacing.x - first.spacing.x) > 1e-4 ||
          std::abs(s.spacing.y - first.spacing.y) > 1e-4)
        throw Error(path + ": slices of different pixel spacing in series " + chosen->uid + ": " +
                    first.name + " and " + s.name);
    }
  // One orientation rule: columns, rows, slices in increasing position along the normal.
  const glm::dvec3 normal = glm::normalize(glm::cross(first.rowDir, first.colDir));
  for (auto& s : slices) s.position = glm::dot(s.origin, normal);
  std::vector<size_t> order(slices.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return slices[a].position < slices[b].position; });
  std::vector<double> positions;
  std::vector<std::string> names;
  for (size_t i : order) {
    positions.push_back(slices[i].position);
    names.push_back(slices[i].name);
  }
  const int64_t nz = slices.size() > 1 ? int64_t(slices.size()) : first.frames;
  double dz = slices.size() > 1 ? checkSliceSpacing(path, positions, names) : first.spacing.z;
  checkVolumeDims(path, first.cols, first.rows, nz, o.maxDim);
  const uint64_t count = uint64_t(first.cols) * uint64_t(first.rows) * uint64_t(nz);
  checkMemoryBudget(path, "reading " + std::to_string(count) + " voxels",
                    count * 4 + uint64_t(first.cols) * first.rows * first.frames * 8);

  v.dims = {int(first.cols), int(first.rows), int(nz)};
  v.spacing = {first.spacing.x, first.spacing.y, dz > 0 && std::isfinite(dz) ? dz : 1.0};
  v.direction = glm::dmat3(first.rowDir, first.colDir, normal);
  v.hasDirection = true;
  v.voxels.resize(count);
  const size_t perSlice = size_t(first.cols) * first.rows * first.frames;
  bool firstSlope = true;
  for (size_t k = 0; k < order.size(); ++k) {
    itk::GDCMImageIO& io = *ios[order[k]];
    const std::string& file = slices[order[k]].file;
    try {
      itk::ImageIORegion region(io.GetNumberOfDimensions());
      for (unsigned i = 0; i < io.GetNumberOfDimensions(); ++i) {
        region.SetIndex(i, 0);
        region.SetSize(i, io.GetDimensions(i));
      }
      io.SetIORegion(region);
      std::vector<char> buf(io.GetImageSizeInBytes());
      io.Read(buf.data());
      for (auto& w : checkItkMessages(messages, file)) v.warnings.push_back(w);
      convertItkVoxels(io.GetComponentType(), buf.data(), perSlice, v.voxels.data() + k * perSlice,
                       file);
    } catch (const itk::ExceptionObject& e) {
      failRead(file, text::trim(e.GetDescription()));
    }
    if (firstSlope) {
      v.slope = io.GetRescaleSlope();
      v.intercept = io.GetRescaleIntercept();
      firstSlope = false;
    } else if (io.GetRescaleSlope() != v.slope || io.GetRescaleIntercept() != v.intercept) {
      v.slope = std::nan("");  // per-slice rescale (PET does this): applied, but not one pair
    }
  }
  return v;
}

}  // namespace strata::io
