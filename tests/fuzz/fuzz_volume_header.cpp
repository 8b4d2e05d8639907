// The strict volume header checks (core/io/volume_headers.h), no ITK: the first byte picks the
// parser, the rest is its input. Each refuses with strata::Error or accepts; anything else
// (another exception, a crash, a giant allocation, a hang) is a finding.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/error.h"
#include "io/volume_headers.h"

using namespace strata;
using namespace strata::io;

namespace {

const std::string& scratch() {
  static const std::string dir = [] {
    std::string name = "strata-fuzz-";
    name += std::to_string(getpid());
    auto d = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t mode = data[0] % 8;  // bits 3..5 pick the file name of mode 6, bit 7 spacing
  const unsigned char* b = data + 1;
  const size_t n = size - 1;
  const std::string text(reinterpret_cast<const char*>(b), n);
  HeaderCheckOptions o;
  o.maxDim = 2048;
  o.spacingGiven = data[0] & 0x80;
  size_t end = 0;
  try {
    switch (mode) {
      case 0:
        (void)parseNiftiHeader(b, n, "f.nii", o);
        break;
      case 1:
        (void)parseNrrdHeader(text, scratch() + "/f.nrrd", o, end);
        if (end > n) std::abort();
        break;
      case 2:
        (void)parseMetaImageHeader(text, scratch() + "/f.mha", o, end);
        if (end > n) std::abort();
        break;
      case 3:
      case 4: {
        size_t at = 0;
        const StreamCheck s = inflateStream(
            [&](unsigned char* out, size_t want) {
              const size_t k = std::min(want, n - at);
              std::memcpy(out, b + at, k);
              at += k;
              return k;
            },
            mode == 3 ? DataEncoding::Gzip : DataEncoding::Zlib, "f.gz", 352, 1 << 22);
        if (s.head.size() > 352) std::abort();
        break;
      }
      case 5: {
        // Slice positions: doubles from the input, sorted as the reader sorts them.
        std::vector<double> p;
        std::vector<std::string> names;
        for (size_t i = 0; i + 8 <= n && p.size() < 64; i += 8) {
          double x;
          std::memcpy(&x, b + i, 8);
          if (!std::isfinite(x)) continue;
          p.push_back(x);
          names.push_back(std::string("s").append(std::to_string(p.size())));
        }
        std::sort(p.begin(), p.end());
        (void)checkSliceSpacing("f", p, names);
        break;
      }
      case 7: {
        // A DICOM file's meta group: the transfer syntax strata names in errors.
        const std::string path = scratch() + "/f.dcm";
        std::ofstream(path, std::ios::binary).write(text.data(), std::streamsize(n));
        const std::string ts = dicomTransferSyntax(path);
        (void)transferSyntaxName(ts);
        if (ts.size() > n) std::abort();
        break;
      }
      default: {
        // The file-level check on a real file of each format: data sizes, skips, detached files.
        static const char* names[] = {"f.nii", "f.nii.gz", "f.nrrd", "f.nhdr", "f.mha", "f.mhd"};
        const std::string path = scratch() + "/" + names[(data[0] >> 3) % 6];
        std::ofstream(path, std::ios::binary).write(text.data(), std::streamsize(n));
        (void)checkVolumeFile(path, o);
        break;
      }
    }
  } catch (const Error&) {
  }
  return 0;
}
