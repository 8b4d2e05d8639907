#pragma once
// Image files behind a small interface, so the render core never includes a format library.
// OpenImageIO implements it; the lean build reports that it cannot.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace strata::io {

struct Image {
  int width = 0, height = 0;
  std::vector<std::string> channels;              // e.g. R G B A diffuse.R ... depth.Z
  std::vector<bool> floatChannel;                 // EXR: 32-bit float where true, half elsewhere
  std::vector<float> pixels;                      // interleaved, row 0 at the top
  std::map<std::string, std::string> attributes;  // header metadata

  int channelIndex(const std::string& name) const {
    for (size_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return static_cast<int>(i);
    return -1;
  }
  float at(int x, int y, int c) const {
    return pixels[(size_t(y) * width + x) * channels.size() + c];
  }
};

// Writes atomically (temporary file, then rename); the format follows the extension.
// 8-bit formats take values already in [0, 1] (encode first). Throws Error.
void writeImage(const std::string& path, const Image& image);
// Limits checked from the header, before any pixel is read or allocated.
struct ImageLimits {
  int maxSide = 0;  // the GL's largest 2D texture, when the image becomes one (0: none)
  // Bytes per pixel the caller keeps beside the read pixels (an RGBA32F copy for the GL: 16).
  uint64_t extraBytesPerPixel = 0;
};
// Every channel as float. Checks the size against `limits` and the memory budget
// (volume_headers.h) first. Throws Error naming the file.
Image readImage(const std::string& path, const ImageLimits& limits = {});
// Width, height and channel count from the header alone. Throws Error.
struct ImageInfo {
  int width = 0, height = 0, channels = 0;
};
ImageInfo probeImage(const std::string& path);
// Throws Error "PATH: ..." when an image of this size breaks the limits or the budget.
void checkImageLimits(const std::string& path, const ImageInfo& info, const ImageLimits& limits);
bool imageFormatsAvailable();

}  // namespace strata::io
