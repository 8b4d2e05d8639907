#include "nodes.h"

namespace strata {

void registerBuiltinNodes(Registry& reg) {
  using namespace nodes;
  for (auto make :
       {volumeDecl, transferFunctionDecl, environmentDecl, cameraDecl, surfacesDecl, cutPlaneDecl,
        cutSphereDecl, cutBoxDecl, cutawayDecl, firstHitDecl,
        isoBeautyDecl, shadeDecl, ambientOcclusionDecl, scatterDecl, fastScatterDecl,
        transmissionDecl, lightCacheDecl, denoiseDecl, compositeDecl, outputDecl})
    reg.add(make());
}

const Registry& builtinRegistry() {
  static const Registry reg = [] {
    Registry r;
    registerBuiltinNodes(r);
    return r;
  }();
  return reg;
}

}  // namespace strata
