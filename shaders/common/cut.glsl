// Cut-aways: signed distances to the removed regions, negative inside them, mirroring
// core/cut/cut_geometry.h (whose unit tests pin the formulas). Shapes are grouped by the Cutaway
// that applied them; a group combines its shapes by union (min) or intersection (max) and cuts
// the surfaces in its mask. Only the groups the program's rays see are bound (nodes/cut_bindings):
// a light ray's program without a physical group has CUT_SHAPES 0 and none of this code.
// The cut's structure (each shape's kind, the groups, their surfaces) is compiled in: the
// binder writes cutDistance's body as straight-line code (CUT_DISTANCE_FUNCTION below), since a
// generic loop over shapes and kinds made FirstHit six times slower on llvmpipe. Its numbers
// are uniforms, so moving or animating a cut recompiles nothing.
const bool kCutGroupCaps[CUT_GROUPS] = bool[](CUT_GROUP_CAPS);
uniform vec3 uCutPoint[CUT_SHAPES];   // plane: a point; sphere, box: the centre
uniform vec3 uCutVec[CUT_SHAPES];     // plane: unit normal; box: half extents
uniform float uCutRadius[CUT_SHAPES];
uniform float uCutSign[CUT_SHAPES];   // −1: inverted
#if CUT_MATERIALS > 0
uniform float uCutIso[CUT_MATERIALS];  // the surfaces' isovalues: whose material a value is
#endif

const float kCutNone = 1e30;

float cutPlane(vec3 p, int i) { return -dot(p - uCutPoint[i], uCutVec[i]) * uCutSign[i]; }
float cutSphere(vec3 p, int i) { return (length(p - uCutPoint[i]) - uCutRadius[i]) * uCutSign[i]; }
float cutBox(vec3 p, int i) {
  vec3 q = abs(p - uCutPoint[i]) - uCutVec[i];
  return -(length(max(q, vec3(0.0))) + min(max(q.x, max(q.y, q.z)), 0.0)) * uCutSign[i];
}

// float cutDistance(vec3 p, int k, out int group): the distance for surface k, the nearest of
// the groups that cut it (each group the min, for union, or max, for intersection, of its
// shapes); `group` gets that group, −1 where none cuts k.
CUT_DISTANCE_FUNCTION

// Without per-surface groups every surface has the same distance: callers ask for surface 0,
// and the compiler shares one evaluation among them.
#if CUT_MATERIALS > 0
#define CUT_SURFACE(k) (k)
#else
#define CUT_SURFACE(k) 0
#endif

float cutDistance(vec3 p, int k) {
  int g;
  return cutDistance(p, CUT_SURFACE(k), g);
}

// Whose material a value is: the surface with the largest isovalue below it; below them all,
// the one with the smallest (so the air in an opening goes with the outermost surface).
int cutMaterialOf(float v) {
#if CUT_MATERIALS > 0
  int best = -1, lowest = 0;
  for (int k = 0; k < CUT_MATERIALS; ++k) {
    if (uCutIso[k] < v && (best < 0 || uCutIso[k] > uCutIso[best])) best = k;
    if (uCutIso[k] < uCutIso[lowest]) lowest = k;
  }
  return best >= 0 ? best : lowest;
#else
  return 0;  // every group cuts every surface: any index will do
#endif
}

bool cutRemovesMaterial(vec3 p, float v) { return cutDistance(p, cutMaterialOf(v)) < 0.0; }

#ifdef NUM_SURFACES
// The same rule among a pass's own isovalues (FirstHit's, AO's): whether a value is surface k's
// material, above iso[k] and below every larger one. A cap of k lies in k's material.
bool cutIsMaterialOf(float v, int k, float iso[NUM_SURFACES]) {
  if (!(v > iso[k])) return false;
  for (int j = 0; j < NUM_SURFACES; ++j)
    if (iso[j] > iso[k] && iso[j] < v) return false;
  return true;
}
#endif

// The largest distance over every material: a ball of radius r around p with this below −r is
// removed whatever the values in it (a brick a march may skip).
float cutDistanceAllMaterials(vec3 p) {
#if CUT_MATERIALS > 0
  float d = -kCutNone;
  for (int k = 0; k < CUT_MATERIALS; ++k) d = max(d, cutDistance(p, k));
  return d;
#else
  return cutDistance(p, 0);
#endif
}

// The cut face's normal for surface k at p: out of what remains, into the removed region.
vec3 cutNormal(vec3 p, int k) {
  const float h = 1e-4;
  vec3 g = vec3(cutDistance(p + vec3(h, 0, 0), k) - cutDistance(p - vec3(h, 0, 0), k),
                cutDistance(p + vec3(0, h, 0), k) - cutDistance(p - vec3(0, h, 0), k),
                cutDistance(p + vec3(0, 0, h), k) - cutDistance(p - vec3(0, 0, h), k));
  float len = length(g);
  return len > 0.0 ? -g / len : vec3(0.0, 0.0, 1.0);
}

// Where along o + t d, between a (distance da) and b (distance db of the other sign), the cut's
// boundary for surface k lies: bisection, then a secant step (exact for a plane).
float refineCut(vec3 o, vec3 d, float a, float b, float da, float db, int k, int refine) {
  for (int j = 0; j < refine; ++j) {
    float m = 0.5 * (a + b);
    float dm = cutDistance(o + d * m, k);
    if ((dm < 0.0) == (da < 0.0)) {
      a = m;
      da = dm;
    } else {
      b = m;
      db = dm;
    }
  }
  float denom = da - db;
  return abs(denom) > 1e-30 ? a + (b - a) * clamp(da / denom, 0.0, 1.0) : 0.5 * (a + b);
}
