#pragma once
// Image files behind a small interface, so the render core never includes a format library.
// OpenImageIO implements it; the lean build reports that it cannot.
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
// Every channel as float. Throws Error.
Image readImage(const std::string& path);
bool imageFormatsAvailable();

}  // namespace strata::io
