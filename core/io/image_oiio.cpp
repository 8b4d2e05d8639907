#include <OpenImageIO/imageio.h>

#include <filesystem>

#include "base/atomic_file.h"
#include "base/error.h"
#include "io/image_io.h"
#include "io/volume_headers.h"

namespace strata::io {

bool imageFormatsAvailable() {
  return true;
}

void writeImage(const std::string& path, const Image& img) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) throw Error(path + ": no image writer for this extension (" + OIIO::geterror() + ")");
    const bool exr = std::filesystem::path(path).extension() == ".exr";
    const int nch = static_cast<int>(img.channels.size());
    OIIO::ImageSpec spec(img.width, img.height, nch,
                         exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    spec.channelnames = img.channels;
    spec.alpha_channel = img.channelIndex("A");
    if (exr) {
      spec.channelformats.clear();
      for (int c = 0; c < nch; ++c) {
        const bool f = c < static_cast<int>(img.floatChannel.size()) && img.floatChannel[c];
        spec.channelformats.push_back(f ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
      }
      spec.attribute("compression", "zip");
    }
    for (const auto& [k, v] : img.attributes) spec.attribute(k, v);
    if (!out->open(tmp, spec)) throw Error(path + ": cannot write: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, img.pixels.data()))
      throw Error(path + ": write failed: " + out->geterror());
    if (!out->close()) throw Error(path + ": write failed: " + out->geterror());
  });
}

ImageInfo probeImage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": image file not found");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
  return {in->spec().width, in->spec().height, in->spec().nchannels};
}

Image readImage(const std::string& path, const ImageLimits& limits) {
  if (!std::filesystem::exists(path)) throw Error(path + ": image file not found");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  checkImageLimits(path, {spec.width, spec.height, spec.nchannels}, limits);
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.channelnames;
  for (const auto& f : spec.channelformats.empty()
                           ? std::vector<OIIO::TypeDesc>(spec.nchannels, spec.format)
                           : spec.channelformats)
    img.floatChannel.push_back(f == OIIO::TypeDesc::FLOAT);
  img.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    throw Error(path + ": cannot read image: " + in->geterror());
  for (const auto& a : spec.extra_attribs)
    if (a.name().string().rfind("strata:", 0) == 0)
      img.attributes[a.name().string()] = a.get_string();
  return img;
}

}  // namespace strata::io
