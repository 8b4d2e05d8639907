// DICOM without GDCM: the meta group's transfer syntax (so an error can name it) and the check
// that a series' slices are evenly spaced, which ITK's readers would otherwise only warn about.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "base/error.h"
#include "io/header_text.h"
#include "io/volume_headers.h"

namespace strata::io {

std::string dicomTransferSyntax(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<unsigned char> b(1 << 14);
  f.read(reinterpret_cast<char*>(b.data()), std::streamsize(b.size()));
  const size_t n = size_t(f.gcount());
  if (n < 132 || std::memcmp(b.data() + 128, "DICM", 4) != 0) return "";
  // The meta group (0002,xxxx) is always explicit VR little endian.
  size_t p = 132;
  while (p + 8 <= n) {
    const unsigned group = b[p] | (b[p + 1] << 8), elem = b[p + 2] | (b[p + 3] << 8);
    if (group != 2) break;
    const std::string vr(reinterpret_cast<const char*>(b.data() + p + 4), 2);
    size_t len, head;
    if (vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN") {
      if (p + 12 > n) break;
      len = size_t(b[p + 8]) | size_t(b[p + 9]) << 8 | size_t(b[p + 10]) << 16 |
            size_t(b[p + 11]) << 24;
      head = 12;
    } else {
      len = b[p + 6] | (b[p + 7] << 8);
      head = 8;
    }
    if (p + head + len > n) break;
    if (elem == 0x10) {
      std::string uid(reinterpret_cast<const char*>(b.data() + p + head), len);
      while (!uid.empty() && (uid.back() == '\0' || uid.back() == ' ')) uid.pop_back();
      return uid;
    }
    p += head + len;
  }
  return "";
}

std::string transferSyntaxName(const std::string& uid) {
  static const std::map<std::string, const char*> names = {
      {"1.2.840.10008.1.2", "implicit VR little endian"},
      {"1.2.840.10008.1.2.1", "explicit VR little endian"},
      {"1.2.840.10008.1.2.1.99", "deflated explicit VR little endian"},
      {"1.2.840.10008.1.2.2", "explicit VR big endian"},
      {"1.2.840.10008.1.2.4.50", "JPEG baseline"},
      {"1.2.840.10008.1.2.4.51", "JPEG extended"},
      {"1.2.840.10008.1.2.4.57", "JPEG lossless"},
      {"1.2.840.10008.1.2.4.70", "JPEG lossless SV1"},
      {"1.2.840.10008.1.2.4.80", "JPEG-LS lossless"},
      {"1.2.840.10008.1.2.4.81", "JPEG-LS near-lossless"},
      {"1.2.840.10008.1.2.4.90", "JPEG 2000 lossless"},
      {"1.2.840.10008.1.2.4.91", "JPEG 2000"},
      {"1.2.840.10008.1.2.4.100", "MPEG-2"},
      {"1.2.840.10008.1.2.4.102", "MPEG-4"},
      {"1.2.840.10008.1.2.4.110", "JPEG XL lossless"},
      {"1.2.840.10008.1.2.4.112", "JPEG XL"},
      {"1.2.840.10008.1.2.4.201", "HTJ2K lossless"},
      {"1.2.840.10008.1.2.4.203", "HTJ2K"},
      {"1.2.840.10008.1.2.5", "RLE lossless"},
  };
  const auto it = names.find(uid);
  return it == names.end() ? uid : std::string(it->second) + " (" + uid + ")";
}

double checkSliceSpacing(const std::string& path, const std::vector<double>& positions,
                         const std::vector<std::string>& names) {
  if (positions.size() < 2) return 0;
  std::vector<double> gaps;
  for (size_t i = 1; i < positions.size(); ++i) gaps.push_back(positions[i] - positions[i - 1]);
  std::vector<double> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double tol = kSliceSpacingTolerance * std::abs(median) + 1e-3;
  auto at = [&](size_t i) {
    return names[i] + " at " + text::num(std::round(positions[i] * 1000) / 1000) + " mm";
  };
  for (size_t i = 0; i < gaps.size(); ++i)
    if (gaps[i] < 1e-3)
      throw Error(path + ": two slices at the same position: " + at(i) + " and " + at(i + 1) +
                  " (two series in one folder? a duplicated file?)");
  for (size_t i = 0; i < gaps.size(); ++i) {
    if (std::abs(gaps[i] - median) <= tol) continue;
    const double k = gaps[i] / median;
    // A whole number of gaps is slices missing (within reason: beyond that it is two series).
    if (k < 1e4 && std::abs(k - std::round(k)) * median <= tol && std::round(k) >= 2)
      throw Error(path + ": missing slice" + (std::round(k) > 2 ? "s" : "") + ": " +
                  std::to_string(int(std::round(k)) - 1) + " between " + at(i) + " and " +
                  at(i + 1) + ", where the slices are " + text::num(median) + " mm apart");
    throw Error(path + ": slice spacing varies: " + text::num(gaps[i]) + " mm between " + at(i) +
                " and " + at(i + 1) + ", " + text::num(median) +
                " mm elsewhere (strata needs even spacing, within 1%)");
  }
  return median;
}

}  // namespace strata::io
