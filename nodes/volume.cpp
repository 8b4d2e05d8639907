// Volume: a scanned (or procedural) scalar field, windowed to [0, 1], uploaded as a 3D texture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "decl_helpers.h"
#include "exec/node_impl.h"
#include "graph/diagnostics.h"
#include "io/volume_headers.h"
#include "io/volume_io.h"
#include "nodes.h"

namespace strata::nodes {

namespace {

io::VolumeData makeSphere(glm::ivec3 dims) {
  // value = 1 − r, r the distance from the centre in half-box units: isovalue c is a sphere
  // of radius (1 − c) half-boxes; the field is linear in r, so trilinear sampling stays close.
  io::VolumeData v;
  v.dims = dims;
  v.source = "procedural sphere";
  v.format = "procedural";
  v.voxels.resize(size_t(dims.x) * dims.y * dims.z);
  size_t i = 0;
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x) {
        const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / glm::dvec3(dims) * 2.0 - 1.0;
        v.voxels[i++] = static_cast<float>(std::max(0.0, 1.0 - glm::length(p)));
      }
  return v;
}

// Mirrors the voxel order along the axes marked 1 (data stored head-down, say).
void flip(io::VolumeData& v, const std::vector<double>& axes) {
  const glm::ivec3 d = v.dims;
  std::vector<float> out(v.voxels.size());
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        const int sx = axes[0] != 0 ? d.x - 1 - x : x, sy = axes[1] != 0 ? d.y - 1 - y : y,
                  sz = axes[2] != 0 ? d.z - 1 - z : z;
        out[(size_t(z) * d.y + y) * d.x + x] = v.voxels[(size_t(sz) * d.y + sy) * d.x + sx];
      }
  v.voxels = std::move(out);
}

// The resampled volume beside the one it is made from.
void checkResampleBudget(const std::string& source, const std::vector<double>& dims,
                         uint64_t inputVoxels) {
  io::checkMemoryBudget(
      source, "resampling to " + formatValue(Value(dims)),
      uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]) * 4 + inputVoxels * 4);
}

// Trilinear resampling to new dims over the same box (benchmarks at a chosen size, e.g. 512³).
// `slices(z, n)` after each of the n output slices: a long resample shows its progress and
// stops on Ctrl-C (the observer's), outside any pass's chunks.
io::VolumeData resample(const io::VolumeData& in, const std::vector<double>& dims, int maxDim,
                        const std::function<void(int, int)>& slices) {
  io::checkVolumeDims(in.source + " (resampled)", int64_t(dims[0]), int64_t(dims[1]),
                      int64_t(dims[2]), maxDim);
  checkResampleBudget(in.source, dims, in.voxels.size());
  io::VolumeData out;  // everything but the voxels, which are made below
  out.source = in.source;
  out.format = in.format;
  out.direction = in.direction;
  out.hasDirection = in.hasDirection;
  out.slope = in.slope;
  out.intercept = in.intercept;
  out.series = in.series;
  out.warnings = in.warnings;
  out.dims = glm::ivec3(int(dims[0]), int(dims[1]), int(dims[2]));
  out.spacing = in.spacing * glm::dvec3(in.dims) / glm::dvec3(out.dims);
  out.voxels.resize(size_t(out.dims.x) * out.dims.y * out.dims.z);
  auto at = [&](int x, int y, int z) {
    x = std::clamp(x, 0, in.dims.x - 1);
    y = std::clamp(y, 0, in.dims.y - 1);
    z = std::clamp(z, 0, in.dims.z - 1);
    return double(in.voxels[(size_t(z) * in.dims.y + y) * in.dims.x + x]);
  };
  size_t i = 0;
  for (int z = 0; z < out.dims.z; ++z) {
    for (int y = 0; y < out.dims.y; ++y)
      for (int x = 0; x < out.dims.x; ++x) {
        const glm::dvec3 u =
            (glm::dvec3(x, y, z) + 0.5) / glm::dvec3(out.dims) * glm::dvec3(in.dims) - 0.5;
        const glm::dvec3 f = glm::floor(u), t = u - f;
        const int x0 = int(f.x), y0 = int(f.y), z0 = int(f.z);
        double v = 0;
        for (int k = 0; k < 8; ++k) {
          const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
          v += at(x0 + dx, y0 + dy, z0 + dz) * (dx ? t.x : 1 - t.x) * (dy ? t.y : 1 - t.y) *
               (dz ? t.z : 1 - t.z);
        }
        out.voxels[i++] = float(v);
      }
    if (slices) slices(z + 1, out.dims.z);
  }
  return out;
}

// Min and max per brick over the texels a trilinear sample inside it can read: the brick's
// own voxels and one more on each side.
void buildBricks(ExecContext& ctx, VolumeResource& v, const std::vector<uint16_t>& texels) {
  const int B = VolumeResource::kBrickSize;
  const glm::ivec3 d = v.dims;
  const glm::ivec3 n = (d + B - 1) / B;
  std::vector<float> mm(size_t(n.x) * n.y * n.z * 2);
  for (int bz = 0; bz < n.z; ++bz)
    for (int by = 0; by < n.y; ++by)
      for (int bx = 0; bx < n.x; ++bx) {
        uint16_t lo = 65535, hi = 0;
        for (int z = std::max(0, bz * B - 1); z <= std::min(d.z - 1, (bz + 1) * B); ++z)
          for (int y = std::max(0, by * B - 1); y <= std::min(d.y - 1, (by + 1) * B); ++y)
            for (int x = std::max(0, bx * B - 1); x <= std::min(d.x - 1, (bx + 1) * B); ++x) {
              const uint16_t t = texels[(size_t(z) * d.y + y) * d.x + x];
              lo = std::min(lo, t);
              hi = std::max(hi, t);
            }
        const size_t i = (size_t(bz) * n.y + by) * n.x + bx;
        mm[2 * i] = lo / 65535.0f;
        mm[2 * i + 1] = hi / 65535.0f;
      }
  v.brickDims = n;
  v.bricks = std::make_shared<gl::Texture>(gl::Texture::create3D(GL_RG32F, n.x, n.y, n.z));
  v.bricks->setFilter(GL_NEAREST, GL_CLAMP_TO_EDGE);
  ctx.gpu().countTexture();
  glTextureSubImage3D(v.bricks->id(), 0, 0, 0, 0, n.x, n.y, n.z, GL_RG, GL_FLOAT, mm.data());
}

// The file (or procedural field) as the parameters describe it, before flip and resample: what
// rendering uploads and what `strata validate` checks. `maxDim` 0: no GL limit known.
io::VolumeData loadVolumeData(const ParamView& p, const std::string& path, int maxDim) {
  glm::dvec3 spacing(1.0);
  if (p.isSet("spacing")) spacing = glm::dvec3(p.vec3("spacing"));
  if (p.text("procedural") == "sphere") {
    const std::vector<double> d =
        p.isSet("dims") ? p.list("dims") : std::vector<double>{64, 64, 64};
    io::checkVolumeDims("procedural sphere", int64_t(d[0]), int64_t(d[1]), int64_t(d[2]), maxDim);
    io::checkMemoryBudget("procedural sphere", "the field",
                          uint64_t(d[0]) * uint64_t(d[1]) * uint64_t(d[2]) * 4);
    io::VolumeData data = makeSphere(glm::ivec3(int(d[0]), int(d[1]), int(d[2])));
    data.spacing = spacing;
    return data;
  }
  if (p.isSet("dims") || io::isRawPath(path)) {
    if (!p.isSet("dims"))
      throw Error(path +
                  ": a raw volume needs 'dims: [x, y, z]' (and 'voxel', 'endian', 'spacing')");
    io::RawVolumeSpec spec;
    spec.path = path;
    const std::vector<double> d = p.list("dims");
    // Checked as 64-bit numbers before anything narrows them to int.
    io::checkVolumeDims(path, int64_t(d[0]), int64_t(d[1]), int64_t(d[2]), maxDim);
    spec.dims = glm::ivec3(int(d[0]), int(d[1]), int(d[2]));
    const auto& names = io::voxelTypeNames();
    spec.type = static_cast<io::VoxelType>(std::find(names.begin(), names.end(), p.text("voxel")) -
                                           names.begin());
    spec.bigEndian = p.text("endian") == "big";
    spec.spacing = spacing;
    spec.headerBytes = static_cast<uint64_t>(p.integer("header_bytes"));
    return io::readRawVolume(spec, maxDim);
  }
  io::VolumeData data = io::readVolumeFile(path, {maxDim, p.isSet("spacing"), p.text("series")});
  if (p.isSet("spacing")) data.spacing = spacing;
  return data;
}

// A volume without one finite value has no data range and nothing to draw: an empty image
// with exit 0 would look like a render. (Some NaN voxels are fine: they read as the window's
// low end.) `after` says what made it so ("" for the file as read).
void checkSomeFinite(const io::VolumeData& d, const std::string& after) {
  if (std::none_of(d.voxels.begin(), d.voxels.end(), [](float x) { return std::isfinite(x); }))
    throw Error(d.source + ": has no finite voxel value" + after + " (every voxel is NaN or ±Inf)");
}

io::VolumeData loadCheckedVolumeData(const ParamView& p, const std::string& path, int maxDim) {
  io::VolumeData data = loadVolumeData(p, path, maxDim);
  checkSomeFinite(data, "");
  return data;
}

// Central differences read one voxel either side (clamped at the box's faces): along an axis of
// 2 voxels every gradient is one-sided, along 1 it is zero. Sound data, so a warning.
std::vector<std::string> thinAxes(const std::string& source, glm::ivec3 read, glm::ivec3 used) {
  std::vector<std::string> w;
  for (int i = 0; i < 3; ++i) {
    const int n = std::min(read[i], used[i]);
    if (n < 3)
      w.push_back(source + ": is " + std::to_string(n) + (n == 1 ? " voxel" : " voxels") +
                  " thin along " + "xyz"[i] +
                  ": its gradients (central differences) along that axis are one-sided or "
                  "zero, so normals there are unreliable");
  }
  return w;
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

class VolumeNode : public NodeImpl {
 public:
  void execute(ExecContext& ctx) override {
    const ParamView& p = ctx.params();
    const int maxDim = ctx.gpu().info().max3DTextureSize;
    const bool procedural = p.text("procedural") == "sphere";
    io::VolumeData data;
    glm::ivec3 readDims(0);
    try {
      data =
          loadCheckedVolumeData(p, procedural ? "" : ctx.resolveInputPath(p.text("path")), maxDim);
      readDims = data.dims;
      const uint64_t count = data.voxels.size();
      if (p.isSet("flip")) {
        io::checkMemoryBudget(data.source, "flipping", count * 8);
        flip(data, p.list("flip"));
      }
      if (p.isSet("resample")) {
        data = resample(data, p.list("resample"), maxDim, [&](int z, int n) {
          if (WorkObserver* o = ctx.run().observer) {
            o->progress(ctx.id() + " (resampling)", z, n);
            if (o->cancelled()) throw Cancelled("node '" + ctx.id() + "': stopped resampling");
          }
        });
        // A NaN voxel spreads to every resampled voxel whose neighbours include it.
        checkSomeFinite(data, " after resampling to " + formatValue(p.get("resample")));
      }
      // 16-bit texels beside the float voxels, and the texture (host memory on llvmpipe).
      io::checkMemoryBudget(data.source,
                            "uploading " + std::to_string(data.voxels.size()) + " voxels",
                            data.voxels.size() * (4 + 2 + 2));
    } catch (const Cancelled&) {
      throw;
    } catch (const Error& e) {
      ctx.fail(e.what());
    }
    for (const auto& w : data.warnings) ctx.reportWarning(w);
    for (const auto& w : thinAxes(data.source, readDims, data.dims)) ctx.reportWarning(w);
    report(ctx, data);
    ctx.setOutput("volume", upload(ctx, data));
  }

 private:
  // What was read, and how its axes lie: the render report and the EXR header carry it.
  static void report(ExecContext& ctx, const io::VolumeData& d) {
    ctx.reportNote("source", d.source);
    if (!d.format.empty()) ctx.reportNote("format", d.format);
    ctx.reportNote("dims", std::to_string(d.dims.x) + " " + std::to_string(d.dims.y) + " " +
                               std::to_string(d.dims.z));
    ctx.reportNote("spacing",
                   number(d.spacing.x) + " " + number(d.spacing.y) + " " + number(d.spacing.z));
    if (d.hasDirection) {
      ctx.reportNote("orientation", io::orientationCode(d));
      ctx.reportNote("direction", io::directionText(d));
    } else if (d.format != "" && d.format != "procedural") {
      ctx.reportNote("orientation", "unknown (the file has none): voxel axes as stored");
    }
    if (std::isnan(d.slope))
      ctx.reportNote("rescale", "per slice (each slice's slope and intercept applied)");
    else if (d.slope != 1 || d.intercept != 0)
      ctx.reportNote("rescale", "slope " + number(d.slope) + ", intercept " + number(d.intercept));
    if (!d.series.empty()) ctx.reportNote("series", d.series);
  }

  std::shared_ptr<VolumeResource> upload(ExecContext& ctx, const io::VolumeData& d) {
    auto v = std::make_shared<VolumeResource>();
    v->dims = d.dims;
    v->spacing = glm::vec3(d.spacing);
    v->source = d.source;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (float x : d.voxels)
      if (std::isfinite(x)) {
        lo = std::min<double>(lo, x);
        hi = std::max<double>(hi, x);
      }
    if (!(lo <= hi))  // execute() checked the file and the resample; nothing else may lose it
      ctx.fail(d.source + ": has no finite voxel value (every voxel is NaN or ±Inf)");
    v->dataMin = lo;
    v->dataMax = hi;
    const std::vector<double> window = ctx.params().list("window");
    if (window.size() == 2) {
      lo = window[0];
      hi = window[1];
    }
    if (hi <= lo) hi = lo + 1;  // a constant volume still maps somewhere sane
    v->windowLo = lo;
    v->windowHi = hi;
    // R16 keeps 1/65535 resolution at half the memory of float; NaN reads as the window's low
    // end and ±Inf clamp, so no non-finite value ever reaches a shader.
    std::vector<uint16_t> texels(d.voxels.size());
    const double scale = 1.0 / (hi - lo);
    for (size_t i = 0; i < texels.size(); ++i) {
      double x = d.voxels[i];
      x = std::isnan(x) ? 0.0 : std::clamp((x - lo) * scale, 0.0, 1.0);
      texels[i] = static_cast<uint16_t>(std::lround(x * 65535.0));
    }
    v->texture =
        std::make_shared<gl::Texture>(gl::Texture::create3D(GL_R16, d.dims.x, d.dims.y, d.dims.z));
    ctx.gpu().countTexture();
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage3D(v->texture->id(), 0, 0, 0, 0, d.dims.x, d.dims.y, d.dims.z, GL_RED,
                        GL_UNSIGNED_SHORT, texels.data());
    buildBricks(ctx, *v, texels);
    const glm::vec3 extent = glm::vec3(d.dims) * v->spacing;
    const float longest = std::max(extent.x, std::max(extent.y, extent.z));
    v->boxMax = 0.5f * extent / longest;
    v->boxMin = -v->boxMax;
    return v;
  }
};

void check(const NodeSpec& n, const ParamView& p, Diagnostics& diags) {
  const bool procedural = p.text("procedural") != "none";
  if (!procedural && !p.isSet("path"))
    diags.error(n.loc, n.id,
                "Volume needs 'path' (a .nii/.nii.gz/.nrrd/.nhdr/.mha/.mhd or raw file) "
                "or 'procedural: sphere'");
  if (p.isSet("dims")) {
    const std::vector<double> d = p.list("dims");
    for (int i = 0; i < 3; ++i) {
      if (d[i] != std::floor(d[i]) || d[i] < 1) {
        diags.error(n.param("dims")->loc, n.id, "'dims' must be three positive whole numbers");
        break;
      }
      if (d[i] > 2147483647.0) {
        diags.error(n.param("dims")->loc, n.id,
                    "'dims' " + formatValue(p.get("dims")) + " exceed what one volume can hold");
        break;
      }
    }
  }
  const std::vector<double> w = p.list("window");
  if (!w.empty() && (w.size() != 2 || !(w[1] > w[0])))
    diags.error(n.param("window") ? n.param("window")->loc : n.loc, n.id,
                "'window' is [low, high] in raw data values, with high > low");
  if (p.isSet("spacing")) {
    const glm::vec3 s = p.vec3("spacing");
    if (!(s.x > 0 && s.y > 0 && s.z > 0))
      diags.error(n.param("spacing")->loc, n.id, "'spacing' must be positive on every axis");
  }
}

// strata validate: the same reader as rendering, short of the upload (no GL, so no texture
// limit but the memory budget's).
void checkFiles(const NodeSpec& n, const ParamView& p, const std::string& dir, Diagnostics& diags) {
  try {
    const bool procedural = p.text("procedural") == "sphere";
    uint64_t voxels = 0;
    std::string source = "procedural sphere";
    if (procedural) {
      const std::vector<double> d =
          p.isSet("dims") ? p.list("dims") : std::vector<double>{64, 64, 64};
      voxels = uint64_t(d[0]) * uint64_t(d[1]) * uint64_t(d[2]);
    } else if (p.isSet("path")) {
      std::filesystem::path f(p.text("path"));
      if (f.is_relative()) f = (std::filesystem::path(dir) / f).lexically_normal();
      const io::VolumeData d = loadCheckedVolumeData(p, f.string(), 0);
      voxels = d.voxels.size();
      source = d.source;
    }
    if (p.isSet("resample")) checkResampleBudget(source, p.list("resample"), voxels);
  } catch (const Error& e) {
    diags.error(n.param("path") ? n.param("path")->loc : n.loc, n.id, e.what());
  }
}

}  // namespace

NodeDecl volumeDecl() {
  NodeDecl d;
  d.type = "Volume";
  d.category = NodeCategory::Resource;
  d.doc =
      "A scalar volume: NIfTI, NRRD, MetaImage or raw (plain or gzip), or a procedural test "
      "field. Windowed to [0, 1] and placed in a box whose longest side is 1 world unit.";
  d.params = {
      [] {
        ParamDecl p = pathParam("path",
                                "volume file or DICOM folder (or one file of a DICOM series), "
                                "relative to the graph file");
        p.folders = true;
        return p;
      }(),
      stringParam("series", Value{},
                  "DICOM: which series of a folder holding several (its UID, number or "
                  "description)"),
      enumParam("procedural", "none", {"none", "sphere"},
                "a test field instead of a file: 'sphere' is 1 − r (r in half-box units)"),
      vec3Param("dims", Value{}, "raw or procedural: voxels along x, y, z"),
      enumParam("voxel", "uint8", io::voxelTypeNames(), "raw: voxel type"),
      enumParam("endian", "little", {"little", "big"}, "raw: byte order"),
      vec3Param("spacing", Value{}, "voxel size (mm) along x, y, z; default: the file's, or 1"),
      intParam("header_bytes", 0, "raw: bytes to skip before the voxels", 0),
      listParam("window", Value{}, "[low, high] raw values mapped to 0 and 1; default: data range"),
      vec3Param(
          "flip", Value{},
          "mirror the voxel order along the axes marked 1, e.g. [0, 0, 1] for head-down slices", 0,
          1),
      vec3Param("resample", Value{},
                "resample trilinearly to these dims (e.g. [512, 512, 512] for benchmarks)", 1,
                1 << 20),
  };
  d.outputs = {{"volume", PortType::Volume, "the windowed volume in its world box"}};
  d.check = check;
  d.checkFiles = checkFiles;
  d.create = [] { return std::make_unique<VolumeNode>(); };
  return d;
}

}  // namespace strata::nodes
