// The lean build has no OpenImageIO.
#include "base/error.h"
#include "io/image_io.h"

namespace strata::io {

bool imageFormatsAvailable() {
  return false;
}

void writeImage(const std::string& path, const Image&) {
  throw Error(path + ": this strata was built without OpenImageIO (STRATA_WITH_OIIO=OFF)");
}

Image readImage(const std::string& path, const ImageLimits&) {
  throw Error(path + ": this strata was built without OpenImageIO (STRATA_WITH_OIIO=OFF)");
}

ImageInfo probeImage(const std::string& path) {
  throw Error(path + ": this strata was built without OpenImageIO (STRATA_WITH_OIIO=OFF)");
}

}  // namespace strata::io
