#pragma once
// A random permutation of {0, ..., n-1} evaluated one element at a time, in O(1) expected time
// and no memory: the idea of Kensler 2013 ("Correlated Multi-Jittered Sampling", Pixar TM
// 13-01). A bijection of [0, 2^k) built from invertible steps (xor with a key, multiplication by
// an odd number modulo 2^k, xor with a right shift of itself) is restricted to [0, n) by cycle
// walking (Black & Rogaway 2002): apply it again until the value lands below n. A final random
// rotation (+ offset mod n, the offset from separately hashed bits of the key) makes each
// element's image uniform over keys even where the bijection alone is weak (n = 2, 3, ...),
// which is what the unbiasedness of the samplers built on it rests on. The 64-bit key is
// already well mixed (sample_keys.h): its low half keys the bijection, its high half the offset.
#include <bit>
#include <cstdint>

namespace mcrt {

// The permutations of one count, its constants (bit width, mask, shifts) computed once: a
// sampler whose counts are fixed at construction keeps one per count.
class PermutationDomain {
 public:
  PermutationDomain() = default;
  explicit PermutationDomain(uint32_t count)
      : count_(count),
        mask_(count <= 1 ? 0u : mask_of(std::bit_width(count - 1))),
        shift_a_(count <= 1 ? 1 : std::bit_width(count - 1) / 2 + 1),
        shift_b_(count <= 1 ? 1 : std::bit_width(count - 1) / 3 + 1) {}

  uint32_t count() const { return count_; }

  // The image of `element` (< count) under the permutation chosen by `permutation_key`.
  uint32_t element(uint32_t element, uint64_t permutation_key) const {
    if (count_ <= 1) return 0;
    const uint32_t key = static_cast<uint32_t>(permutation_key);
    const uint32_t odd_key = key | 1u;
    uint32_t v = element;
    do {
      v = (v ^ key) & mask_;
      v = (v * 0xe170893du) & mask_;
      v ^= v >> shift_a_;
      v = (v + (key >> 11)) & mask_;
      v = (v * odd_key) & mask_;
      v ^= v >> shift_b_;
      v = (v * 0x9e501cc3u) & mask_;
      v ^= v >> shift_a_;
    } while (v >= count_);
    const uint32_t offset = static_cast<uint32_t>(((permutation_key >> 32) * count_) >> 32);
    const uint32_t rotated = v + offset;
    // The wrap as arithmetic, not a branch: it is taken about half the time, at random.
    return rotated - (count_ & -static_cast<uint32_t>(rotated >= count_));
  }

 private:
  static uint32_t mask_of(int bits) { return bits >= 32 ? 0xffffffffu : (1u << bits) - 1u; }

  uint32_t count_ = 1;
  uint32_t mask_ = 0;
  int shift_a_ = 1;  // right shifts of at least 1 keep each step invertible
  int shift_b_ = 1;
};

inline uint32_t permutation_element(uint32_t element, uint32_t count, uint64_t permutation_key) {
  return PermutationDomain(count).element(element, permutation_key);
}

}  // namespace mcrt
