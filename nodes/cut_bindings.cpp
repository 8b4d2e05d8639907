#include "cut_bindings.h"

namespace strata::nodes {

namespace {

// The groups a view's rays see.
std::vector<const cut::Group*> visible(const VolumeResource& vol, cut::View view) {
  std::vector<const cut::Group*> out;
  if (!vol.cut) return out;
  for (const auto& g : vol.cut->groups)
    if (!g.shapes.empty() && (view == cut::View::Camera || g.physical)) out.push_back(&g);
  return out;
}

}  // namespace

std::vector<float> normalizedIso(const VolumeResource& vol, const SurfacesResource& surf) {
  std::vector<float> out;
  for (float iso : surf.iso) {
    const double raw = surf.units == SurfacesResource::Units::Raw
                           ? iso
                           : vol.windowLo + iso * (vol.windowHi - vol.windowLo);
    out.push_back(float(vol.normalize(raw)));
  }
  return out;
}

bool seesCut(const VolumeResource& vol, cut::View view) {
  return !visible(vol, view).empty();
}

gl::Defines cutDefines(const VolumeResource& vol, cut::View view) {
  const auto groups = visible(vol, view);
  int shapes = 0;
  bool caps = false;
  for (const cut::Group* g : groups) {
    shapes += int(g->shapes.size());
    caps = caps || g->caps;
  }
  if (shapes == 0) return {{"CUT_SHAPES", "0"}};
  const bool perSurface = vol.cut->perSurface();
  return {{"CUT_SHAPES", std::to_string(shapes)},
          {"CUT_GROUPS", std::to_string(groups.size())},
          {"CUT_MATERIALS", std::to_string(perSurface ? vol.cut->iso.size() : 0)},
          {"CUT_CAPS", caps ? "1" : "0"}};
}

int64_t cutLoopPasses(const VolumeResource& vol, cut::View view) {
  int64_t n = 0;
  for (const cut::Group* g : visible(vol, view)) n += 1 + int64_t(g->shapes.size());
  return n;
}

int64_t cutPassesPerSample(const VolumeResource& vol, cut::View view) {
  const int64_t distance = cutLoopPasses(vol, view);
  if (distance == 0) return 0;
  return 1 + distance + (vol.cut->perSurface() ? int64_t(vol.cut->iso.size()) : 0);
}

void bindCut(GLuint p, const VolumeResource& vol, cut::View view) {
  const auto groups = visible(vol, view);
  if (groups.empty()) return;
  std::vector<GLint> kind, groupEnd, groupUnion, groupSurfaces, groupCaps;
  std::vector<GLfloat> point, vec, radius, sign;
  for (const cut::Group* g : groups) {
    for (const cut::Shape& s : g->shapes) {
      kind.push_back(s.kind == cut::Kind::Plane ? 0 : s.kind == cut::Kind::Sphere ? 1 : 2);
      const glm::dvec3 v = s.kind == cut::Kind::Plane ? s.normal : s.halfSize;
      for (int c = 0; c < 3; ++c) {
        point.push_back(float(s.point[c]));
        vec.push_back(float(v[c]));
      }
      radius.push_back(float(s.radius));
      sign.push_back(s.invert ? -1.0f : 1.0f);
    }
    groupEnd.push_back(GLint(kind.size()));
    groupUnion.push_back(g->combine == cut::Combine::Union ? 1 : 0);
    groupSurfaces.push_back(GLint(g->surfaces & 0x7fffffffu));
    groupCaps.push_back(g->caps ? 1 : 0);
  }
  auto ints = [p](const char* name, const std::vector<GLint>& v) {
    glProgramUniform1iv(p, glGetUniformLocation(p, name), GLsizei(v.size()), v.data());
  };
  ints("uCutKind", kind);
  ints("uCutGroupEnd", groupEnd);
  ints("uCutGroupUnion", groupUnion);
  ints("uCutGroupSurfaces", groupSurfaces);
  ints("uCutGroupCaps", groupCaps);
  glProgramUniform3fv(p, glGetUniformLocation(p, "uCutPoint"), GLsizei(kind.size()), point.data());
  glProgramUniform3fv(p, glGetUniformLocation(p, "uCutVec"), GLsizei(kind.size()), vec.data());
  gl::setUniformArray(p, "uCutRadius", radius);
  gl::setUniformArray(p, "uCutSign", sign);
  if (vol.cut->perSurface()) gl::setUniformArray(p, "uCutIso", vol.cut->iso);
}

}  // namespace strata::nodes
