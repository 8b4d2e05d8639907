#include "support/volume_fixtures.h"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace strata::test {

Bytes readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), {});
}

void writeBytes(const std::string& path, const Bytes& b) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

Bytes gzipBytes(const Bytes& raw) {
  z_stream zs{};
  deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  Bytes out(deflateBound(&zs, uLong(raw.size())) + 64);
  zs.next_in = const_cast<unsigned char*>(raw.data());
  zs.avail_in = uInt(raw.size());
  zs.next_out = out.data();
  zs.avail_out = uInt(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

namespace {

template <typename T>
void put(Bytes& b, size_t at, T v, bool big) {
  unsigned char tmp[sizeof(T)];
  std::memcpy(tmp, &v, sizeof(T));
  if (big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(tmp[i], tmp[sizeof(T) - 1 - i]);
  std::memcpy(b.data() + at, tmp, sizeof(T));
}

}  // namespace

Nifti Nifti::ramp() {
  Nifti n;
  const int count = n.dim[0] * n.dim[1] * n.dim[2];
  for (int i = 0; i < count; ++i) {
    const int16_t v = int16_t(i * 10 - 100);
    n.data.push_back(uint8_t(v & 0xff));
    n.data.push_back(uint8_t((v >> 8) & 0xff));
  }
  return n;
}

Bytes Nifti::bytes() const {
  Bytes b(352, 0);
  const bool big = bigEndian;
  put<int32_t>(b, 0, sizeofHdr, big);
  put<int16_t>(b, 40, ndim, big);
  for (int i = 0; i < 7; ++i) put<int16_t>(b, 42 + 2 * i, dim[i], big);
  put<int16_t>(b, 70, datatype, big);
  put<int16_t>(b, 72, bitpix, big);
  put<float>(b, 76, 1.0f, big);  // pixdim[0]: qfac
  for (int i = 0; i < 3; ++i) put<float>(b, 80 + 4 * i, pixdim[i], big);
  put<float>(b, 108, voxOffset, big);
  put<float>(b, 112, sclSlope, big);
  put<float>(b, 116, sclInter, big);
  put<int16_t>(b, 252, qformCode, big);
  put<int16_t>(b, 254, sformCode, big);
  for (int i = 0; i < 12; ++i) put<float>(b, 280 + 4 * i, srow[i], big);
  std::memcpy(b.data() + 344, magic.data(), std::min<size_t>(4, magic.size()));
  Bytes data = this->data;
  if (big && bitpix == 16)
    for (size_t i = 0; i + 1 < data.size(); i += 2) std::swap(data[i], data[i + 1]);
  b.insert(b.end(), data.begin(), data.end());
  return b;
}

namespace {

// Explicit VR little endian data elements, in the order given (callers sort by tag).
struct Writer {
  Bytes out;
  void u16(unsigned v) {
    out.push_back(uint8_t(v & 0xff));
    out.push_back(uint8_t(v >> 8));
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
  }
  void element(unsigned group, unsigned elem, const char* vr, Bytes value) {
    const bool longForm = !std::strcmp(vr, "OB") || !std::strcmp(vr, "OW") ||
                          !std::strcmp(vr, "SQ") || !std::strcmp(vr, "UN");
    if (value.size() % 2) value.push_back(!std::strcmp(vr, "UI") || longForm ? 0 : ' ');
    u16(group);
    u16(elem);
    out.push_back(uint8_t(vr[0]));
    out.push_back(uint8_t(vr[1]));
    if (longForm) {
      u16(0);
      u32(uint32_t(value.size()));
    } else {
      u16(unsigned(value.size()));
    }
    out.insert(out.end(), value.begin(), value.end());
  }
  void text(unsigned g, unsigned e, const char* vr, const std::string& s) {
    element(g, e, vr, Bytes(s.begin(), s.end()));
  }
  void us(unsigned g, unsigned e, unsigned v) {
    element(g, e, "US", Bytes{uint8_t(v & 0xff), uint8_t(v >> 8)});
  }
};

std::string ds(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(10);
  for (size_t i = 0; i < v.size(); ++i) s << (i ? "\\" : "") << v[i];
  return s.str();
}

}  // namespace

Bytes DicomSlice::bytes() const {
  const std::string sop = sopUid.empty() ? seriesUid + "." + std::to_string(instance) : sopUid;
  const std::string ctImage = "1.2.840.10008.5.1.4.1.1.2";
  Writer meta;
  meta.element(0x0002, 0x0001, "OB", Bytes{0, 1});
  meta.text(0x0002, 0x0002, "UI", ctImage);
  meta.text(0x0002, 0x0003, "UI", sop);
  meta.text(0x0002, 0x0010, "UI", transferSyntax);
  meta.text(0x0002, 0x0012, "UI", "1.2.826.0.1.3680043.2.1125.99");
  Writer head;
  head.out.assign(128, 0);
  for (char c : std::string("DICM")) head.out.push_back(uint8_t(c));
  head.element(0x0002, 0x0000, "UL",
               Bytes{uint8_t(meta.out.size()), uint8_t(meta.out.size() >> 8), 0, 0});
  head.out.insert(head.out.end(), meta.out.begin(), meta.out.end());

  Writer d;
  d.text(0x0008, 0x0016, "UI", ctImage);
  d.text(0x0008, 0x0018, "UI", sop);
  d.text(0x0008, 0x0060, "CS", "CT");
  d.text(0x0008, 0x103e, "LO", description);
  d.text(0x0010, 0x0010, "PN", "Phantom^Test");
  d.text(0x0020, 0x000d, "UI", "1.2.826.0.1.3680043.2.1125.2");
  d.text(0x0020, 0x000e, "UI", seriesUid);
  d.text(0x0020, 0x0011, "IS", std::to_string(seriesNumber));
  d.text(0x0020, 0x0013, "IS", std::to_string(instance));
  d.text(0x0020, 0x0032, "DS", ds({position[0], position[1], position[2]}));
  d.text(0x0020, 0x0037, "DS",
         ds({orientation[0], orientation[1], orientation[2], orientation[3], orientation[4],
             orientation[5]}));
  d.us(0x0028, 0x0002, 1);
  d.text(0x0028, 0x0004, "CS", "MONOCHROME2");
  if (frames > 1) d.text(0x0028, 0x0008, "IS", std::to_string(frames));
  d.us(0x0028, 0x0010, unsigned(rows));
  d.us(0x0028, 0x0011, unsigned(cols));
  d.text(0x0028, 0x0030, "DS", ds({pixelSpacing[0], pixelSpacing[1]}));
  d.us(0x0028, 0x0100, 16);
  d.us(0x0028, 0x0101, 16);
  d.us(0x0028, 0x0102, 15);
  d.us(0x0028, 0x0103, 1);
  d.text(0x0028, 0x1052, "DS", ds({intercept}));
  d.text(0x0028, 0x1053, "DS", ds({slope}));
  Bytes px;
  for (int16_t v : pixels) {
    px.push_back(uint8_t(v & 0xff));
    px.push_back(uint8_t((uint16_t(v) >> 8) & 0xff));
  }
  d.element(0x7fe0, 0x0010, "OW", px);
  Bytes all = head.out;
  all.insert(all.end(), d.out.begin(), d.out.end());
  return all;
}

}  // namespace strata::test
