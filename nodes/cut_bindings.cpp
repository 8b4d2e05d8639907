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
  // The structure as straight-line GLSL (common/cut.glsl's cutDistance) and the caps flags.
  std::string body =
      "float cutDistance(vec3 p, int k, out int group) { float best = kCutNone; "
      "group = -1; float d; ";
  std::string capsOf;
  int shape = 0;
  for (size_t g = 0; g < groups.size(); ++g) {
    const cut::Group& grp = *groups[g];
    body += "if (((" + std::to_string(grp.surfaces & 0x7fffffffu) + " >> k) & 1) != 0) { ";
    for (size_t j = 0; j < grp.shapes.size(); ++j, ++shape) {
      const cut::Kind kind = grp.shapes[j].kind;
      const std::string e = std::string(kind == cut::Kind::Plane    ? "cutPlane"
                                        : kind == cut::Kind::Sphere ? "cutSphere"
                                                                    : "cutBox") +
                            "(p, " + std::to_string(shape) + ")";
      body += j == 0 ? "d = " + e + "; "
                     : std::string("d = ") + (grp.combine == cut::Combine::Union ? "min" : "max") +
                           "(d, " + e + "); ";
    }
    body += "if (d < best) { best = d; group = " + std::to_string(g) + "; } } ";
    capsOf += std::string(capsOf.empty() ? "" : ", ") + (grp.caps ? "true" : "false");
  }
  body += "return best; }";
  return {{"CUT_SHAPES", std::to_string(shapes)},
          {"CUT_GROUPS", std::to_string(groups.size())},
          {"CUT_MATERIALS", std::to_string(perSurface ? vol.cut->iso.size() : 0)},
          {"CUT_CAPS", caps ? "1" : "0"},
          {"CUT_GROUP_CAPS", capsOf},
          {"CUT_DISTANCE_FUNCTION", body}};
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
  std::vector<GLfloat> point, vec, radius, sign;
  int count = 0;
  for (const cut::Group* g : groups) {
    for (const cut::Shape& s : g->shapes) {
      ++count;
      const glm::dvec3 v = s.kind == cut::Kind::Plane ? s.normal : s.halfSize;
      for (int c = 0; c < 3; ++c) {
        point.push_back(float(s.point[c]));
        vec.push_back(float(v[c]));
      }
      radius.push_back(float(s.radius));
      sign.push_back(s.invert ? -1.0f : 1.0f);
    }
  }
  glProgramUniform3fv(p, glGetUniformLocation(p, "uCutPoint"), count, point.data());
  glProgramUniform3fv(p, glGetUniformLocation(p, "uCutVec"), count, vec.data());
  gl::setUniformArray(p, "uCutRadius", radius);
  gl::setUniformArray(p, "uCutSign", sign);
  if (vol.cut->perSurface()) gl::setUniformArray(p, "uCutIso", vol.cut->iso);
}

}  // namespace strata::nodes
