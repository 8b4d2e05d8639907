#pragma once
// Analytic test scenes as graph text. The procedural sphere's field is 1 − 2|x| in world units
// (box side 1), so normalized isovalue c is the sphere |x| = (1 − c) / 2.
#include <string>

namespace strata::test {

inline std::string sphereScene(const std::string& surfaces, const std::string& env, int size,
                               const std::string& extraNodes, const std::string& outputLayers,
                               int diffuse = 16, int specular = 16) {
  return "strata: 1\nname: scene\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
         "  sky: {type: Environment, " +
         env +
         "}\n"
         "  cam: {type: Camera, width: " +
         std::to_string(size) + ", height: " + std::to_string(size) +
         ", azimuth: 30, elevation: 20, distance: 1.6}\n"
         "  surf: {type: Surfaces, " +
         surfaces +
         "}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: " +
         std::to_string(diffuse) + ", specular_samples: " + std::to_string(specular) + "}\n" +
         extraNodes + "  out: {type: Output, image: comp, path: o.exr, layers: [" + outputLayers +
         "]}\n";
}

inline const char* kTwoLayerComposite =
    "  comp: {type: Composite, layers: [{input: beauty.diffuse}, {input: beauty.specular, gain: "
    "0.5}]}\n";

}  // namespace strata::test
