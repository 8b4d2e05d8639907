#pragma once
// PCG32 (O'Neill): small, fast, statistically solid, and reproducible across platforms, which
// std:: distributions are not.
#include <cstdint>

namespace strata::sampling {

class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed, uint64_t stream = 1) : inc_((stream << 1u) | 1u) {
    next();
    state_ += seed;
    next();
  }
  uint32_t next() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
  }
  // Uniform in [0, 1), 32 random bits.
  double uniform() { return next() * (1.0 / 4294967296.0); }

 private:
  uint64_t state_ = 0;
  uint64_t inc_;
};

}  // namespace strata::sampling
