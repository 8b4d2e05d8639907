#pragma once
// Measures a driver's per-invocation loop limit: Mesa's llvmpipe stops every loop of a compute
// invocation once 65535 loop passes have run in it (all loops together, no error: gallivm's
// LP_MAX_TGSI_LOOP_ITERATIONS); GPUs have none. A probe shader counts as far as it is let.
#include <cstdint>

namespace strata::gl {

// The number of loop passes after which the current context's driver cut a loop short, or 0
// when a loop of 2^20 passes ran in full. Needs a current GL 4.5 context; costs one dispatch.
int64_t probeLoopLimit();

}  // namespace strata::gl
