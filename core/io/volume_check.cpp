// The file-level half of the strict readers: find the header, hand it to its format's parser
// (nifti_header.cpp, nrrd_header.cpp, metaimage_header.cpp), then hold the voxel data against
// what the header promised. Also the compressed-stream check, the memory budget and the rule
// for what ITK says while it reads.
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "base/error.h"
#include "io/header_text.h"
#include "io/image_io.h"
#include "io/volume_headers.h"

namespace strata::io {

namespace {

constexpr size_t kChunk = 1 << 16;
constexpr size_t kMaxTextHeader = 1 << 20;  // a NRRD or MetaImage header longer is not one
// How far a compressed stream may run past what the header needs before the check gives up
// on it (a stream is checked to its end otherwise; that is what proves it complete).
constexpr uint64_t kCompressedSlack = uint64_t(64) << 20;

std::string lowerPath(const std::string& p) {
  return text::lower(p);
}

std::string dimsText(const VolumeHeader& h) {
  return std::to_string(h.dims[0]) + "x" + std::to_string(h.dims[1]) + "x" +
         std::to_string(h.dims[2]) + " " + voxelTypeNames()[int(h.type)];
}

std::string mib(uint64_t b) {
  return std::to_string((b + (1 << 20) - 1) >> 20) + " MiB";
}

uint64_t fileSize(const std::string& path) {
  std::error_code ec;
  const auto s = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  return s;
}

void requireFile(const std::string& path, const std::string& headerPath) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(path == headerPath ? path + ": volume file not found"
                                   : headerPath + ": its data file " + path + " is not found");
}

bool isGzip(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char m[2] = {0, 0};
  f.read(reinterpret_cast<char*>(m), 2);
  return f.gcount() == 2 && m[0] == 0x1f && m[1] == 0x8b;
}

std::function<size_t(unsigned char*, size_t)> fileReader(std::ifstream& f) {
  return [&f](unsigned char* b, size_t n) -> size_t {
    f.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n));
    return static_cast<size_t>(f.gcount());
  };
}

// Compares what is there with what the header needs; `where` says where the data starts.
void compareSizes(VolumeHeader& h, const std::string& headerPath, const std::string& file,
                  uint64_t avail, const std::string& where) {
  const uint64_t need = h.dataBytes();
  // A detached data file is named after its header: the user opened the header.
  const std::string who = file == headerPath ? file : headerPath + ": its data file " + file;
  if (avail < need)
    throw Error(who + ": holds " + std::to_string(avail) + " bytes of voxel data " + where +
                ", but the header's " + dimsText(h) + " needs " + std::to_string(need) +
                " (cut off?)");
  if (avail > need)
    h.warnings.push_back(who + ": " + std::to_string(avail - need) +
                         " bytes after the voxel data are ignored");
}

void checkData(VolumeHeader& h, const std::string& headerPath, uint64_t start) {
  const std::string& file = h.dataFile;
  requireFile(file, headerPath);
  const std::string who = file == headerPath ? file : headerPath + ": its data file " + file;
  const uint64_t size = fileSize(file);
  std::ifstream f(file, std::ios::binary);
  f.seekg(static_cast<std::streamoff>(std::min(start, size)));
  uint64_t pos = std::min(start, size);
  for (int64_t skipped = 0; skipped < h.lineSkip;) {
    const int c = f.get();
    if (c == EOF)
      throw Error(who + ": ends before the " + std::to_string(h.lineSkip) +
                  " lines the header says to skip");
    ++pos;
    if (c == '\n') ++skipped;
  }
  const std::string where = start > 0 || h.lineSkip > 0
                                ? "after its header (byte " + std::to_string(pos) + ")"
                                : "in the file";
  switch (h.encoding) {
    case DataEncoding::Raw: {
      if (h.dataOffset == -1) {  // the voxels are the file's last bytes
        if (size - pos < h.dataBytes())
          throw Error(who + ": holds " + std::to_string(size - pos) + " bytes after its header, " +
                      "but the header's " + dimsText(h) + " needs " +
                      std::to_string(h.dataBytes()) + " (cut off?)");
        return;
      }
      const uint64_t skip = uint64_t(h.dataOffset);
      if (pos + skip > size)
        throw Error(who + ": the header skips " + std::to_string(skip) + " bytes, past the end " +
                    "of the file (" + std::to_string(size) + " bytes)");
      compareSizes(h, headerPath, file, size - pos - skip, where);
      return;
    }
    case DataEncoding::Gzip:
    case DataEncoding::Zlib: {
      if (h.compressedBytes > 0 && h.compressedBytes > size - pos)
        throw Error(who + ": CompressedDataSize is " + std::to_string(h.compressedBytes) +
                    ", but only " + std::to_string(size - pos) + " bytes follow the header");
      const uint64_t limit = uint64_t(h.dataOffset) + h.dataBytes() + kCompressedSlack;
      const StreamCheck sc = inflateStream(fileReader(f), h.encoding, who, 0, limit);
      if (sc.uncompressed < uint64_t(h.dataOffset))
        throw Error(who + ": the header skips " + std::to_string(h.dataOffset) +
                    " bytes, but the data decompresses to " + std::to_string(sc.uncompressed));
      compareSizes(h, headerPath, file, sc.uncompressed - uint64_t(h.dataOffset), "decompressed");
      if (sc.trailingBytes > 0)
        h.warnings.push_back(who + ": " + std::to_string(sc.trailingBytes) +
                             " bytes after the compressed data are ignored");
      return;
    }
    case DataEncoding::Ascii:
    case DataEncoding::Hex: {
      // Text data: count the numbers (or hex digits) there are.
      const bool hex = h.encoding == DataEncoding::Hex;
      uint64_t count = 0;
      bool inToken = false;
      std::vector<char> buf(kChunk);
      while (f) {
        f.read(buf.data(), std::streamsize(buf.size()));
        for (std::streamsize i = 0; i < f.gcount(); ++i) {
          const unsigned char c = static_cast<unsigned char>(buf[i]);
          if (hex) {
            if (std::isxdigit(c))
              ++count;
            else if (!std::isspace(c))
              throw Error(who + ": '" + std::string(1, char(c)) + "' in hex-encoded data");
          } else {
            const bool sep = std::isspace(c) || c == ',';
            if (!sep && !inToken) ++count;
            inToken = !sep;
          }
        }
      }
      const uint64_t need = hex ? 2 * h.dataBytes() : h.voxelCount();
      const std::string unit = hex ? " hex digits" : " numbers";
      if (count < need)
        throw Error(who + ": holds " + std::to_string(count) + unit + ", but the header's " +
                    dimsText(h) + " needs " + std::to_string(need) + " (cut off?)");
      if (count > need)
        h.warnings.push_back(who + ": " + std::to_string(count - need) + unit +
                             " after the voxel data are ignored");
      return;
    }
  }
}

std::string readHead(const std::string& path, size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<size_t>(f.gcount()));
  return s;
}

}  // namespace

StreamCheck inflateStream(const std::function<size_t(unsigned char*, size_t)>& read,
                          DataEncoding encoding, const std::string& path, size_t keep,
                          uint64_t limit) {
  const bool gzip = encoding == DataEncoding::Gzip;
  z_stream zs{};
  // gzip only (15 + 16), or zlib and gzip recognized by their headers (15 + 32: MetaIO's rule).
  if (inflateInit2(&zs, gzip ? 15 + 16 : 15 + 32) != Z_OK) throw Error(path + ": zlib failed");
  struct End {
    z_stream& z;
    ~End() { inflateEnd(&z); }
  } end{zs};
  std::vector<unsigned char> in(kChunk), out(kChunk);
  StreamCheck sc;
  bool eof = false, any = false;
  const char* kind = gzip ? "gzip" : "compressed";
  auto refill = [&] {
    if (zs.avail_in > 0) std::memmove(in.data(), zs.next_in, zs.avail_in);
    const size_t n = eof ? 0 : read(in.data() + zs.avail_in, in.size() - zs.avail_in);
    if (n == 0) eof = true;
    any = any || n > 0;
    zs.next_in = in.data();
    zs.avail_in += static_cast<uInt>(n);
  };
  for (;;) {
    if (zs.avail_in == 0) refill();
    if (!any) throw Error(path + ": the " + std::string(kind) + " data is empty");
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    const int ret = inflate(&zs, Z_NO_FLUSH);
    const size_t produced = out.size() - zs.avail_out;
    if (sc.head.size() < keep)
      sc.head.append(reinterpret_cast<const char*>(out.data()),
                     std::min(produced, keep - sc.head.size()));
    sc.uncompressed += produced;
    if (sc.uncompressed > limit)
      throw Error(path + ": the " + std::string(kind) + " data decompresses to more than " +
                  std::to_string(limit) + " bytes, far more than its header needs");
    if (ret == Z_STREAM_END) {
      // gzip allows several members back to back; anything else after the end is not data.
      if (zs.avail_in < 2 && !eof) refill();
      if (gzip && zs.avail_in >= 2 && zs.next_in[0] == 0x1f && zs.next_in[1] == 0x8b) {
        inflateReset(&zs);
        continue;
      }
      sc.trailingBytes = zs.avail_in;
      zs.avail_in = 0;
      while (!eof) {
        const size_t n = read(in.data(), in.size());
        if (n == 0) eof = true;
        sc.trailingBytes += n;
      }
      return sc;
    }
    if (ret == Z_OK) continue;
    if (ret == Z_BUF_ERROR && !(eof && zs.avail_in == 0)) continue;
    if (ret == Z_BUF_ERROR)
      throw Error(path + ": the " + std::string(kind) + " stream is cut short: it ends after " +
                  std::to_string(sc.uncompressed) +
                  " uncompressed bytes, without the trailer that closes it (an incomplete "
                  "download or copy?)");
    const std::string why = zs.msg ? zs.msg : "zlib error " + std::to_string(ret);
    // zlib's "incorrect data check" / "incorrect length check" are the trailer's CRC and size.
    throw Error(path + ": the " + std::string(kind) + " data is corrupt (" + why + ") after " +
                std::to_string(sc.uncompressed) + " uncompressed bytes");
  }
}

VolumeHeader checkVolumeFile(const std::string& path, const HeaderCheckOptions& o) {
  const std::string p = lowerPath(path);
  requireFile(path, path);
  VolumeHeader h;
  if (p.ends_with(".nii") || p.ends_with(".nii.gz")) {
    const bool gz = isGzip(path);
    if (gz && p.ends_with(".nii"))
      throw Error(path +
                  ": is gzip-compressed but named .nii (ITK would read it as plain "
                  "NIfTI; rename it .nii.gz)");
    uint64_t total = 0;
    StreamCheck sc;
    if (gz) {
      std::ifstream f(path, std::ios::binary);
      sc = inflateStream(fileReader(f), DataEncoding::Gzip, path, 352,
                         memoryBudgetBytes() + kCompressedSlack);
      total = sc.uncompressed;
    } else {
      sc.head = readHead(path, 352);
      total = fileSize(path);
    }
    h = parseNiftiHeader(reinterpret_cast<const unsigned char*>(sc.head.data()), sc.head.size(),
                         path, o);
    const std::string bytes = gz ? " bytes uncompressed" : " bytes";
    if (uint64_t(h.dataOffset) > total)
      throw Error(path + ": vox_offset " + std::to_string(h.dataOffset) +
                  " is beyond the end of the file (" + std::to_string(total) + bytes + ")");
    compareSizes(h, path, path, total - uint64_t(h.dataOffset),
                 "after vox_offset " + std::to_string(h.dataOffset));
    if (sc.trailingBytes > 0)
      h.warnings.push_back(path + ": " + std::to_string(sc.trailingBytes) +
                           " bytes after the end of the gzip stream are ignored");
    return h;
  }
  const bool nrrd = p.ends_with(".nrrd") || p.ends_with(".nhdr");
  const bool meta = p.ends_with(".mha") || p.ends_with(".mhd");
  if (!nrrd && !meta)
    throw Error(path +
                ": unknown volume format (valid: .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd, a "
                "DICOM file or folder, or raw with dims and type given)");
  const std::string head = readHead(path, kMaxTextHeader);
  size_t headerEnd = 0;
  h = nrrd ? parseNrrdHeader(head, path, o, headerEnd)
           : parseMetaImageHeader(head, path, o, headerEnd);
  if (headerEnd >= kMaxTextHeader && h.dataFile == path)
    throw Error(path + ": no end of the header within its first " + mib(kMaxTextHeader));
  checkData(h, path, h.dataFile == path ? headerEnd : 0);
  return h;
}

ItkSeverity classifyItkMessage(const std::string& text) {
  // Only what concerns the geometry strata does not use (voxel axes are taken as stored; the
  // direction is reported, never applied) leaves the voxels sound. Everything else — data not
  // read completely, a failed decompression, a header ITK had to guess — is an error.
  static const char* sound[] = {"qform",       "sform",       "direction cosine",
                                "orientation", "Orientation", "origin"};
  for (const char* s : sound)
    if (text.find(s) != std::string::npos) return ItkSeverity::Warning;
  return ItkSeverity::Error;
}

uint64_t memoryBudgetBytes() {
  if (const char* e = std::getenv("STRATA_MEMORY_BUDGET_MB")) {
    int64_t mb = 0;
    if (text::toInt(e, mb) && mb > 0) return uint64_t(mb) << 20;
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return uint64_t(pages) * uint64_t(page) / 2;
  return uint64_t(4) << 30;
}

void checkMemoryBudget(const std::string& path, const std::string& what, uint64_t bytes) {
  const uint64_t budget = memoryBudgetBytes();
  if (bytes > budget)
    throw Error(path + ": " + what + " needs " + mib(bytes) + ", more than the memory budget of " +
                mib(budget) + " (STRATA_MEMORY_BUDGET_MB; default half the machine's memory)");
}

}  // namespace strata::io

namespace strata::io {

// Images share the memory budget; their check lives beside it, without OIIO.
void checkImageLimits(const std::string& path, const ImageInfo& info, const ImageLimits& limits) {
  const std::string size = std::to_string(info.width) + "x" + std::to_string(info.height);
  if (info.width < 1 || info.height < 1 || info.channels < 1)
    throw Error(path + ": the image header says " + size + " with " +
                std::to_string(info.channels) + " channels: there are no pixels");
  if (limits.maxSide > 0 && (info.width > limits.maxSide || info.height > limits.maxSide))
    throw Error(path + ": " + size + " is larger than the largest 2D texture this GL supports (" +
                std::to_string(limits.maxSide) + " per side)");
  const uint64_t pixels = uint64_t(info.width) * uint64_t(info.height);
  checkMemoryBudget(path,
                    "a " + size + " image with " + std::to_string(info.channels) + " channels",
                    pixels * (uint64_t(info.channels) * 4 + limits.extraBytesPerPixel));
}

}  // namespace strata::io
