#pragma once
// The cut a volume carries, for the shaders (common/cut.glsl). Each pass asks for the view of
// its rays: the camera's (FirstHit) sees every group, light rays (AO, the scattering layers,
// the LightCache) only the physical ones, so a `light: camera` cut compiles out of their
// programs and leaves them bit for bit what they were.
#include "exec/resources.h"
#include "gl/shader_library.h"

namespace strata::nodes {

constexpr int kMaxCutShapes = 16;

// The surfaces' isovalues in the volume's [0, 1] units (what FirstHit finds).
std::vector<float> normalizedIso(const VolumeResource& vol, const SurfacesResource& surf);

// CUT_SHAPES, CUT_GROUPS, CUT_MATERIALS and CUT_CAPS for the view; CUT_SHAPES 0 without a cut.
gl::Defines cutDefines(const VolumeResource& vol, cut::View view);
void bindCut(GLuint program, const VolumeResource& vol, cut::View view);
// True when the view's rays see some cut of the volume.
bool seesCut(const VolumeResource& vol, cut::View view);
// Loop passes one cutDistance costs (groups and shapes), for a pass's WorkShape; 0 without a cut.
int64_t cutLoopPasses(const VolumeResource& vol, cut::View view);
// What a march step through the material adds: the material's surface and its distance.
int64_t cutPassesPerSample(const VolumeResource& vol, cut::View view);

}  // namespace strata::nodes
