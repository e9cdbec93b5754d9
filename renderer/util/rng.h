#pragma once
// PCG32 (O'Neill 2014, pcg32_random_r): a small, fast generator with selectable streams.
#include <cstdint>

namespace mcrt {

class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed = 0x853c49e6748fea9bull, uint64_t stream = 0xda3e39cb94b95bdbull) {
    state_ = 0;
    increment_ = (stream << 1u) | 1u;
    next_uint();
    state_ += seed;
    next_uint();
  }

  uint32_t next_uint() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + increment_;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  // Uniform in [0, 1) with 32 random bits; never returns 1.
  double next_double() { return next_uint() * 0x1p-32; }

 private:
  uint64_t state_;
  uint64_t increment_;
};

}  // namespace mcrt
