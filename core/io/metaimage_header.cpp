// MetaImage (.mha with its data attached, .mhd with a detached file): the "Key = Value" header,
// checked before ITK's MetaIO sees it. Keys and meanings: ITK's MetaIO documentation.
#include <algorithm>
#include <map>

#include "base/error.h"
#include "io/header_text.h"
#include "io/volume_headers.h"

namespace strata::io {

namespace {

using namespace text;

// A VoxelType as int; -1 for a MetaIO type strata does not read; -2 for none.
int metaType(const std::string& t) {
  static const std::map<std::string, int> types = {
      {"MET_UCHAR", int(VoxelType::UInt8)},
      {"MET_CHAR", int(VoxelType::Int8)},
      {"MET_USHORT", int(VoxelType::UInt16)},
      {"MET_SHORT", int(VoxelType::Int16)},
      {"MET_UINT", int(VoxelType::UInt32)},
      {"MET_INT", int(VoxelType::Int32)},
      {"MET_FLOAT", int(VoxelType::Float32)},
      {"MET_DOUBLE", int(VoxelType::Float64)},
      {"MET_LONG", -1},
      {"MET_ULONG", -1},
      {"MET_LONG_LONG", -1},
      {"MET_ULONG_LONG", -1},
      {"MET_STRING", -1},
      {"MET_ASCII_CHAR", -1},
  };
  const auto it = types.find(t);
  if (it != types.end()) return it->second;
  if (t.rfind("MET_", 0) == 0) return -1;  // the _ARRAY, _MATRIX and other kinds
  return -2;
}

bool flag(const std::string& v) {
  return !v.empty() && (v[0] == 'T' || v[0] == 't' || v[0] == '1');
}

}  // namespace

VolumeHeader parseMetaImageHeader(std::string_view text, const std::string& path,
                                  const HeaderCheckOptions& o, size_t& headerEnd) {
  auto fail = [&](const std::string& what) -> void { throw Error(path + ": " + what); };
  VolumeHeader h;
  h.format = "MetaImage";
  std::map<std::string, std::string> keys;
  size_t pos = 0;
  int line = 0;
  bool sawDataFile = false;
  while (pos < text.size() && !sawDataFile) {
    const size_t nl = text.find('\n', pos);
    const std::string l =
        trim(text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos));
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line;
    if (l.empty() || l[0] == '#') continue;
    const auto eq = l.find('=');
    if (eq == std::string::npos) {
      if (line == 1) fail("not a MetaImage header: it must start with 'Key = Value' lines");
      fail("line " + std::to_string(line) + " is not 'Key = Value': '" + l.substr(0, 60) + "'");
    }
    const std::string key = trim(l.substr(0, eq)), value = trim(l.substr(eq + 1));
    if (keys.count(key)) fail("line " + std::to_string(line) + ": '" + key + "' is given twice");
    keys[key] = value;
    sawDataFile = key == "ElementDataFile";
  }
  headerEnd = pos;
  if (!sawDataFile)
    fail("no 'ElementDataFile' line (it ends a MetaImage header and says where the voxels are)");
  auto get = [&](const std::string& k) -> const std::string* {
    const auto it = keys.find(k);
    return it == keys.end() ? nullptr : &it->second;
  };
  if (const std::string* t = get("ObjectType"); t && *t != "Image")
    fail("ObjectType is '" + *t + "', not Image");
  const std::string* ndims = get("NDims");
  const std::string* dimSize = get("DimSize");
  const std::string* type = get("ElementType");
  if (!ndims || !dimSize || !type)
    fail(std::string("the header lacks '") +
         (!ndims     ? "NDims"
          : !dimSize ? "DimSize"
                     : "ElementType") +
         "'");
  int64_t nd = 0;
  if (!toInt(*ndims, nd) || nd < 1 || nd > 10)
    fail("NDims '" + *ndims + "' must be a whole number from 1 to 10");
  if (nd < 2) fail("a 1-dimensional MetaImage is not a volume");
  if (nd == 2)
    fail(
        "a 2-dimensional MetaImage is an image, not a volume (NDims = 2); strata reads 3D "
        "volumes");
  const auto sz = words(*dimSize);
  if (int64_t(sz.size()) != nd)
    fail("DimSize has " + std::to_string(sz.size()) + " entries, but NDims is " +
         std::to_string(nd));
  int64_t d[10];
  for (int64_t i = 0; i < nd; ++i)
    if (!toInt(sz[i], d[i]) || d[i] < 1)
      fail("DimSize entry " + std::to_string(i + 1) + " is '" + sz[i] +
           "' (every size must be a whole number of at least 1)");
  for (int64_t i = 3; i < nd; ++i)
    if (d[i] > 1)
      fail("axis " + std::to_string(i + 1) + " has " + std::to_string(d[i]) +
           " samples: a time series; strata reads 3D volumes");
  for (int i = 0; i < 3; ++i) h.dims[i] = i < nd ? d[i] : 1;
  checkVolumeDims(path, h.dims[0], h.dims[1], h.dims[2], o.maxDim);

  const int t = metaType(*type);
  if (t == -2) fail("unknown ElementType '" + *type + "'");
  if (t == -1)
    fail("unsupported voxel type " + *type +
         " (valid: MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT, "
         "MET_DOUBLE)");
  h.type = VoxelType(t);
  if (const std::string* c = get("ElementNumberOfChannels")) {
    int64_t n = 0;
    if (!toInt(*c, n) || n < 1) fail("ElementNumberOfChannels '" + *c + "' must be at least 1");
    if (n != 1) fail(std::to_string(n) + " channels per voxel; strata reads scalar volumes");
  }
  const std::string* msb = get("BinaryDataByteOrderMSB");
  if (!msb) msb = get("ElementByteOrderMSB");
  h.bigEndian = msb && flag(*msb);
  const bool binary = !get("BinaryData") || flag(*get("BinaryData"));
  const bool compressed = get("CompressedData") && flag(*get("CompressedData"));
  if (compressed && !binary) fail("CompressedData is True but BinaryData is False");
  h.encoding = !binary ? DataEncoding::Ascii : compressed ? DataEncoding::Zlib : DataEncoding::Raw;
  if (const std::string* c = get("CompressedDataSize")) {
    int64_t n = 0;
    if (!toInt(*c, n) || n < 1) fail("CompressedDataSize '" + *c + "' must be at least 1");
    h.compressedBytes = uint64_t(n);
  }

  const std::string& file = keys["ElementDataFile"];
  if (file.empty()) fail("ElementDataFile names no file");
  const auto w = words(file);
  if (w[0] == "LIST" || file.find('%') != std::string::npos)
    fail("data in several files ('ElementDataFile = " + file +
         "'); strata reads MetaImage data from one file");
  const bool local = file == "LOCAL" || file == "Local" || file == "local";
  h.dataFile = local ? path : beside(path, file);
  if (const std::string* hs = get("HeaderSize")) {
    if (!toInt(*hs, h.dataOffset) || h.dataOffset < -1)
      fail("HeaderSize '" + *hs + "' must be a whole number ≥ 0 (or -1: the data ends the file)");
    if (local) {
      h.warnings.push_back(path + ": HeaderSize is ignored for LOCAL data");
      h.dataOffset = 0;
    }
    if (h.dataOffset == -1 && h.encoding != DataEncoding::Raw)
      fail("HeaderSize -1 (data at the end of the file) needs uncompressed binary data");
  }

  const std::string* sp = get("ElementSpacing");
  if (!sp) sp = get("ElementSize");
  if (sp) {
    const auto v = words(*sp);
    if (int64_t(v.size()) != nd)
      fail("ElementSpacing has " + std::to_string(v.size()) + " entries, but NDims is " +
           std::to_string(nd));
    for (int i = 0; i < 3 && i < nd; ++i) {
      double x;
      if (!toDouble(v[i], x)) fail("ElementSpacing entry '" + v[i] + "' is not a number");
      if (!(std::abs(x) > 0) || !std::isfinite(x)) {
        if (!o.spacingGiven)
          fail("axis " + std::to_string(i + 1) + " has spacing " + num(x) +
               "; give 'spacing: [x, y, z]' in the graph if the file's is wrong");
      } else {
        h.spacing[i] = std::abs(x);
      }
    }
  }
  return h;
}

}  // namespace strata::io
