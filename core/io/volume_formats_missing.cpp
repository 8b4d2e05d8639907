// The lean build has no ITK: raw volumes only.
#include "base/error.h"
#include "io/volume_io.h"

namespace strata::io {

bool volumeFormatsAvailable() {
  return false;
}

VolumeData readVolumeFile(const std::string& path, const VolumeReadOptions&) {
  throw Error(path +
              ": this strata was built without ITK (STRATA_WITH_ITK=OFF), so it reads "
              "raw volumes only; give dims and type for a raw file");
}

}  // namespace strata::io
