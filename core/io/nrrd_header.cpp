// NRRD (.nrrd with attached data, .nhdr with a detached data file): the text header, checked
// field by field before ITK's NrrdIO sees it. Field names and meanings: Teem's NRRD format
// definition (teem.sourceforge.net/nrrd/format.html).
#include <algorithm>
#include <map>

#include "base/error.h"
#include "io/header_text.h"
#include "io/volume_headers.h"

namespace strata::io {

namespace {

using namespace text;

// A VoxelType as int; -1 for a real NRRD type strata does not read; -2 for none.
int nrrdType(const std::string& t) {
  static const std::map<std::string, int> types = {
      {"signed char", int(VoxelType::Int8)},
      {"int8", int(VoxelType::Int8)},
      {"int8_t", int(VoxelType::Int8)},
      {"uchar", int(VoxelType::UInt8)},
      {"unsigned char", int(VoxelType::UInt8)},
      {"uint8", int(VoxelType::UInt8)},
      {"uint8_t", int(VoxelType::UInt8)},
      {"short", int(VoxelType::Int16)},
      {"short int", int(VoxelType::Int16)},
      {"signed short", int(VoxelType::Int16)},
      {"signed short int", int(VoxelType::Int16)},
      {"int16", int(VoxelType::Int16)},
      {"int16_t", int(VoxelType::Int16)},
      {"ushort", int(VoxelType::UInt16)},
      {"unsigned short", int(VoxelType::UInt16)},
      {"unsigned short int", int(VoxelType::UInt16)},
      {"uint16", int(VoxelType::UInt16)},
      {"uint16_t", int(VoxelType::UInt16)},
      {"int", int(VoxelType::Int32)},
      {"signed int", int(VoxelType::Int32)},
      {"int32", int(VoxelType::Int32)},
      {"int32_t", int(VoxelType::Int32)},
      {"uint", int(VoxelType::UInt32)},
      {"unsigned int", int(VoxelType::UInt32)},
      {"uint32", int(VoxelType::UInt32)},
      {"uint32_t", int(VoxelType::UInt32)},
      {"float", int(VoxelType::Float32)},
      {"double", int(VoxelType::Float64)},
      {"longlong", -1},
      {"long long", -1},
      {"long long int", -1},
      {"signed long long", -1},
      {"signed long long int", -1},
      {"int64", -1},
      {"int64_t", -1},
      {"ulonglong", -1},
      {"unsigned long long", -1},
      {"unsigned long long int", -1},
      {"uint64", -1},
      {"uint64_t", -1},
      {"block", -1},
  };
  const auto it = types.find(t);
  return it == types.end() ? -2 : it->second;
}

// Every field Teem's NRRD knows; anything else makes Teem (and so ITK) refuse the file.
const std::vector<std::string>& knownFields() {
  static const std::vector<std::string> f = {"dimension",
                                             "type",
                                             "sizes",
                                             "endian",
                                             "encoding",
                                             "data file",
                                             "datafile",
                                             "line skip",
                                             "lineskip",
                                             "byte skip",
                                             "byteskip",
                                             "spacings",
                                             "space directions",
                                             "space dimension",
                                             "space",
                                             "space units",
                                             "space origin",
                                             "measurement frame",
                                             "kinds",
                                             "centers",
                                             "centerings",
                                             "labels",
                                             "units",
                                             "content",
                                             "thicknesses",
                                             "axis mins",
                                             "axismins",
                                             "axis maxs",
                                             "axismaxs",
                                             "min",
                                             "max",
                                             "old min",
                                             "oldmin",
                                             "old max",
                                             "oldmax",
                                             "sample units",
                                             "sampleunits",
                                             "block size",
                                             "blocksize",
                                             "number"};
  return f;
}

}  // namespace

VolumeHeader parseNrrdHeader(std::string_view text, const std::string& path,
                             const HeaderCheckOptions& o, size_t& headerEnd) {
  auto fail = [&](const std::string& what) -> void { throw Error(path + ": " + what); };
  if (text.size() < 8 || text.substr(0, 7) != "NRRD000" || text[7] < '1' || text[7] > '5')
    fail("not a NRRD file: it must start with 'NRRD0001' to 'NRRD0005'");
  VolumeHeader h;
  h.format = "NRRD";
  std::map<std::string, std::pair<std::string, int>> fields;  // name → (value, line)
  size_t pos = 0;
  int line = 0;
  headerEnd = text.size();
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    const std::string raw(text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos));
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line;
    const std::string l = trim(raw);
    if (line == 1) continue;  // the magic
    if (raw.empty() || raw == "\r") {
      headerEnd = pos;  // a blank line ends the header; attached data follows
      break;
    }
    if (l.empty() || l[0] == '#') continue;
    if (const auto kv = l.find(":="); kv != std::string::npos) continue;  // key/value pairs
    auto colon = l.find(": ");
    if (colon == std::string::npos && l.back() == ':') colon = l.size() - 1;
    if (colon == std::string::npos)
      fail("line " + std::to_string(line) + " is not 'field: value': '" + l.substr(0, 60) + "'");
    const std::string name = l.substr(0, colon);
    const auto& known = knownFields();
    if (std::find(known.begin(), known.end(), name) == known.end())
      fail("line " + std::to_string(line) + ": unknown NRRD field '" + name + "'");
    if (fields.count(name))
      fail("line " + std::to_string(line) + ": field '" + name + "' is given twice");
    fields[name] = {colon + 2 <= l.size() ? trim(l.substr(colon + 2)) : "", line};
  }
  auto field = [&](const std::string& a, const std::string& b = "") -> const std::string* {
    if (auto it = fields.find(a); it != fields.end()) return &it->second.first;
    if (!b.empty())
      if (auto it = fields.find(b); it != fields.end()) return &it->second.first;
    return nullptr;
  };

  const std::string* dimension = field("dimension");
  const std::string* type = field("type");
  const std::string* sizes = field("sizes");
  const std::string* encoding = field("encoding");
  if (!dimension || !type || !sizes || !encoding)
    fail(std::string("the header lacks '") +
         (!dimension ? "dimension"
          : !type    ? "type"
          : !sizes   ? "sizes"
                     : "encoding") +
         "' (a NRRD header needs dimension, type, sizes and encoding)");
  int64_t nd = 0;
  if (!toInt(*dimension, nd) || nd < 1 || nd > 16)
    fail("dimension '" + *dimension + "' must be a whole number from 1 to 16");
  if (nd < 2) fail("a 1-dimensional NRRD is not a volume");
  const auto sz = words(*sizes);
  if (int64_t(sz.size()) != nd)
    fail("sizes has " + std::to_string(sz.size()) + " entries, but dimension is " +
         std::to_string(nd));
  int64_t d[16];
  for (int64_t i = 0; i < nd; ++i)
    if (!toInt(sz[i], d[i]) || d[i] < 1)
      fail("sizes entry " + std::to_string(i + 1) + " is '" + sz[i] +
           "' (every size must be a whole number of at least 1)");
  for (int64_t i = 3; i < nd; ++i)
    if (d[i] > 1)
      fail("axis " + std::to_string(i + 1) + " has " + std::to_string(d[i]) +
           " samples: a time series or several values per voxel; strata reads scalar 3D volumes");
  for (int i = 0; i < 3; ++i) h.dims[i] = i < nd ? d[i] : 1;
  checkVolumeDims(path, h.dims[0], h.dims[1], h.dims[2], o.maxDim);

  const int t = nrrdType(*type);
  if (t == -2) fail("unknown NRRD type '" + *type + "'");
  if (t == -1)
    fail("unsupported voxel type " + *type + " (valid: 8/16/32-bit integers, float, double)");
  h.type = VoxelType(t);

  const std::string enc = *encoding;
  if (enc == "raw")
    h.encoding = DataEncoding::Raw;
  else if (enc == "gzip" || enc == "gz")
    h.encoding = DataEncoding::Gzip;
  else if (enc == "ascii" || enc == "text" || enc == "txt")
    h.encoding = DataEncoding::Ascii;
  else if (enc == "hex")
    h.encoding = DataEncoding::Hex;
  else if (enc == "bzip2" || enc == "bz2")
    fail("bzip2-encoded data: ITK's NRRD reader has no bzip2 (re-save it raw or gzip)");
  else
    fail("unknown encoding '" + enc + "' (valid: raw, gzip, ascii, hex)");

  const bool binary = h.encoding == DataEncoding::Raw || h.encoding == DataEncoding::Gzip ||
                      h.encoding == DataEncoding::Hex;
  if (const std::string* e = field("endian")) {
    if (*e != "little" && *e != "big") fail("endian '" + *e + "' must be little or big");
    h.bigEndian = *e == "big";
  } else if (binary && voxelBytes(h.type) > 1) {
    fail("no 'endian' field, which " + *type + " voxels in " + enc + " encoding need");
  }

  if (const std::string* f = field("data file", "datafile")) {
    const auto w = words(*f);
    if (f->empty()) fail("'data file' names no file");
    if (w[0] == "LIST" || (w.size() >= 3 && f->find('%') != std::string::npos))
      fail("data in several files ('data file: " + *f + "'); strata reads NRRD data from one file");
    h.dataFile = beside(path, *f);
  } else {
    h.dataFile = path;
  }
  const bool attached = !field("data file", "datafile");
  if (attached && headerEnd == text.size() && h.dataBytes() > 0)
    fail("the header has no 'data file' and no blank line after which attached data would start");
  if (const std::string* s = field("line skip", "lineskip")) {
    if (!toInt(*s, h.lineSkip) || h.lineSkip < 0)
      fail("line skip '" + *s + "' must be a whole number ≥ 0");
  }
  if (const std::string* s = field("byte skip", "byteskip")) {
    if (!toInt(*s, h.dataOffset) || h.dataOffset < -1)
      fail("byte skip '" + *s + "' must be a whole number ≥ 0 (or -1: the data ends the file)");
    if (h.dataOffset == -1 && h.encoding != DataEncoding::Raw)
      fail("byte skip -1 (data at the end of the file) needs raw encoding, not " + enc);
  }

  // Spacing: from 'space directions' (the length of each axis vector), else 'spacings'.
  std::vector<double> spacing;
  if (const std::string* s = field("space directions")) {
    if (!field("space") && !field("space dimension"))
      fail("'space directions' needs a 'space' or 'space dimension' field to say what they are in");
    // "(1,0,0) (0,1,0) (0,0,2.5)", with "none" for non-spatial axes.
    std::string v = *s;
    size_t p = 0;
    while (p < v.size()) {
      while (p < v.size() && v[p] == ' ') ++p;
      if (p >= v.size()) break;
      if (v.compare(p, 4, "none") == 0) {
        spacing.push_back(std::nan(""));
        p += 4;
        continue;
      }
      if (v[p] != '(') fail("cannot read space directions '" + v + "'");
      const size_t close = v.find(')', p);
      if (close == std::string::npos) fail("cannot read space directions '" + v + "'");
      std::string inner = v.substr(p + 1, close - p - 1);
      std::replace(inner.begin(), inner.end(), ',', ' ');
      double len2 = 0;
      for (const auto& c : words(inner)) {
        double x;
        if (!toDouble(c, x) || !std::isfinite(x))
          fail("space directions entry '(" + v.substr(p + 1, close - p - 1) +
               ")' holds a value that is not a finite number");
        len2 += x * x;
      }
      spacing.push_back(std::sqrt(len2));
      p = close + 1;
    }
  } else if (const std::string* s = field("spacings")) {
    for (const auto& w : words(*s)) {
      double x;
      if (!toDouble(w, x)) fail("spacings entry '" + w + "' is not a number");
      spacing.push_back(std::abs(x));
    }
  }
  if (!spacing.empty() && int64_t(spacing.size()) != nd)
    fail("the spacing fields have " + std::to_string(spacing.size()) +
         " entries, but dimension is " + std::to_string(nd));
  for (int i = 0; i < 3 && i < int(spacing.size()); ++i) {
    if (std::isnan(spacing[i])) {
      h.warnings.push_back(path + ": axis " + std::to_string(i + 1) +
                           " has no spacing (nan); 1 assumed");
    } else if (!(spacing[i] > 0) || !std::isfinite(spacing[i])) {
      if (!o.spacingGiven)
        fail("axis " + std::to_string(i + 1) + " has spacing " + num(spacing[i]) +
             "; give 'spacing: [x, y, z]' in the graph if the file's is wrong");
    } else {
      h.spacing[i] = spacing[i];
    }
  }
  return h;
}

}  // namespace strata::io
