#pragma once
// The keys every randomization is derived from, at one 64-bit mix per step (sampler.h: a value
// must cost a few nanoseconds, so no long hash chain or generator set-up per value).
//
//   seed_key(seed)                     once per sampler
//   sample_key(seed key, pixel, word)  once per (pixel, dimension, set), (pixel, index, pair), ...
//   derived_key(key, word)             once per digit, point, ... below such a key
//
// derived_key(key, w) = mix_bits(key + (w + 1) * golden) is output w of SplitMix64 (Steele, Lea
// & Flood 2014) started at state `key`: distinct words give distinct inputs of a bijective mix
// with full avalanche, hence outputs that behave as independent uniform 64-bit numbers. The
// `+ 1` keeps word 0 away from the key itself. sample_key adds the pixel as two more Weyl
// strides, x * gamma_x + y * gamma_y, with odd constants of random-looking bits, so the inputs
// of nearby (pixel, word) differ by sums of those constants: one mix instead of a chain.
#include <cstdint>

#include "samplers/sampler.h"
#include "util/hash.h"

namespace mcrt {

inline constexpr uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ull;

inline uint64_t seed_key(uint64_t seed) { return mix_bits(seed + kGoldenGamma); }

inline uint64_t derived_key(uint64_t key, uint64_t word) {
  return mix_bits(key + (word + 1) * kGoldenGamma);
}

inline uint64_t sample_key(uint64_t seed_key, const PixelSample& s, uint64_t word) {
  return mix_bits(seed_key + s.x * 0xd1b54a32d192ed03ull + s.y * 0xaef17502108ef2d9ull +
                  (word + 1) * kGoldenGamma);
}

// Two 32-bit words as one 64-bit word, e.g. (set, dimension) or (index, dimension pair).
constexpr uint64_t pack_words(uint32_t high, uint32_t low) {
  return static_cast<uint64_t>(high) << 32 | low;
}

// n / d and n % d for a divisor fixed at construction, by Lemire, Kaser & Kurz's multiply-high
// ("Faster remainder by direct computation", 2019): exact for every 32-bit n and d >= 2; d = 1
// is a predictable branch. A hardware division is 20-40 cycles; this is 2 multiplications.
__extension__ typedef unsigned __int128 Uint128;  // __extension__: -Wpedantic knows no __int128

class FastDivider {
 public:
  FastDivider() = default;
  explicit FastDivider(uint32_t divisor)
      : divisor_(divisor), magic_(divisor > 1 ? UINT64_MAX / divisor + 1 : 0) {}

  uint32_t divisor() const { return divisor_; }
  uint32_t quotient(uint32_t n) const {
    if (divisor_ == 1) return n;
    return static_cast<uint32_t>((static_cast<Uint128>(magic_) * n) >> 64);
  }
  uint32_t remainder(uint32_t n) const {
    if (divisor_ == 1) return 0;
    const uint64_t low = magic_ * n;
    return static_cast<uint32_t>((static_cast<Uint128>(low) * divisor_) >> 64);
  }

 private:
  uint32_t divisor_ = 1;
  uint64_t magic_ = 0;
};

}  // namespace mcrt
