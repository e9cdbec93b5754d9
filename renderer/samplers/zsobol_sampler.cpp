#include "samplers/zsobol_sampler.h"

#include <array>
#include <bit>

#include "samplers/sample_keys.h"
#include "samplers/scrambled_sobol_pair.h"
#include "util/hash.h"

namespace mcrt {
namespace {

constexpr int kMortonBitsPerAxis = 14;

// Bits of v below 2^14 spread to the even bit positions.
uint64_t spread_bits(uint32_t v) {
  uint64_t x = v & ((1u << kMortonBitsPerAxis) - 1u);
  x = (x | (x << 8)) & 0x00ff00ffull;
  x = (x | (x << 4)) & 0x0f0f0f0full;
  x = (x | (x << 2)) & 0x33333333ull;
  x = (x | (x << 1)) & 0x55555555ull;
  return x;
}

// All 24 permutations of {0,1,2,3}, each packed as four 2-bit images (image of digit j in
// bits 2j..2j+1), in lexicographic order.
constexpr std::array<uint8_t, 24> all_permutations_of_four() {
  std::array<uint8_t, 24> table{};
  int n = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 4; ++d)
          if (a != b && a != c && a != d && b != c && b != d && c != d)
            table[n++] = static_cast<uint8_t>(a | b << 2 | c << 4 | d << 6);
  return table;
}
constexpr std::array<uint8_t, 24> kPermutationsOfFour = all_permutations_of_four();

}  // namespace

ZSobolSampler::ZSobolSampler(uint32_t samples_per_pixel, uint64_t seed)
    : log2_count_(std::bit_width(samples_per_pixel - 1)), seed_key_(seed_key(seed)) {}

uint64_t ZSobolSampler::digit_key(uint32_t dimension, uint32_t set) const {
  return derived_key(seed_key_, pack_words(set, dimension));
}

uint64_t ZSobolSampler::global_index(const PixelSample& s, uint32_t dimension) const {
  return permuted_index(s, digit_key(dimension, s.index >> log2_count_));
}

uint64_t ZSobolSampler::permuted_index(const PixelSample& s, uint64_t key) const {
  const uint32_t count_mask = (1u << log2_count_) - 1u;
  const uint64_t morton = spread_bits(s.x) | (spread_bits(s.y) << 1);
  const uint64_t code = (morton << log2_count_) | (s.index & count_mask);
  const int total_bits = 2 * kMortonBitsPerAxis + static_cast<int>(log2_count_);
  // With an odd number of bits the lowest digit is binary: flip it by a hash of the rest.
  const int lowest_digit_bits = total_bits & 1;
  uint64_t permuted = lowest_digit_bits ? (code & 1u) ^ (mix_bits((code >> 1) ^ key) & 1u) : 0;
  // The digits' hashes are independent of each other, so the loop runs them in parallel.
  for (int shift = lowest_digit_bits; shift < total_bits; shift += 2) {
    const uint32_t digit = (code >> shift) & 3u;
    const uint64_t higher_digits = code >> (shift + 2);
    const uint8_t permutation = kPermutationsOfFour[(mix_bits(higher_digits ^ key) >> 32) % 24];
    permuted |= static_cast<uint64_t>((permutation >> (2 * digit)) & 3u) << shift;
  }
  return permuted;
}

double ZSobolSampler::get_1d(const PixelSample& s, uint32_t dimension) const {
  return get_2d(s, dimension).x;
}

glm::dvec2 ZSobolSampler::get_2d(const PixelSample& s, uint32_t dimension) const {
  const uint64_t key = digit_key(dimension, s.index >> log2_count_);
  const uint64_t index = permuted_index(s, key);
  // The scrambling is the same for every pixel: the pixel is already in the index.
  return owen_scrambled_sobol_pair(index, derived_key(key, 0));
}

}  // namespace mcrt
