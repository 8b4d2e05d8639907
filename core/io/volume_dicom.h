#pragma once
// DICOM series through ITK's GDCM IO. Internal to the ITK readers of core/io.
#include <string>
#include <vector>

#include "io/volume_io.h"

namespace strata::io {

struct DicomSeries {
  std::string uid, number, description;
  std::vector<std::string> files;  // as GDCM orders them; strata re-sorts by position
  std::string label() const;       // "UID (number 3, 'AX T1')"
};

// The series in a folder. Throws Error when there is none.
std::vector<DicomSeries> listDicomSeries(const std::string& folder);

// `path` is a folder (with `o.series` picking one of several series by UID, number or
// description) or one file of a series. Slices are sorted by position along the slice normal,
// rescaled (Rescale Slope and Intercept), checked for equal size, orientation and even spacing.
VolumeData readDicomVolume(const std::string& path, const VolumeReadOptions& o);

}  // namespace strata::io
