#include "samplers/padded_sobol_sampler.h"

#include "samplers/owen_scrambling.h"
#include "samplers/sample_keys.h"
#include "samplers/sobol_matrices.h"
#include "samplers/unit_interval.h"

namespace mcrt {
namespace {

// The key of dimension pair d in pixel s (the sample index is not in it: the shuffle must be
// the same for all of a pixel's samples). Its low half seeds the index shuffle.
uint64_t pair_key(uint64_t seed_key, const PixelSample& s, uint32_t dimension) {
  return sample_key(seed_key, {s.x, s.y, 0}, dimension);
}

// Burley's nested_uniform_scramble of the index: owen_scramble read as scrambling the bits of
// the index most significant first.
uint32_t shuffle(uint32_t index, uint64_t pair_key) {
  return owen_scramble(index, static_cast<uint32_t>(pair_key));
}

}  // namespace

PaddedSobolSampler::PaddedSobolSampler(uint64_t seed) : seed_key_(seed_key(seed)) {}

uint32_t PaddedSobolSampler::shuffled_index(const PixelSample& s, uint32_t dimension) const {
  return shuffle(s.index, pair_key(seed_key_, s, dimension));
}

double PaddedSobolSampler::get_1d(const PixelSample& s, uint32_t dimension) const {
  return get_2d(s, dimension).x;
}

glm::dvec2 PaddedSobolSampler::get_2d(const PixelSample& s, uint32_t dimension) const {
  const uint64_t key = pair_key(seed_key_, s, dimension);
  const uint32_t index = shuffle(s.index, key);
  const uint64_t seeds = derived_key(key, 0);
  // Sobol dimension 0 is the bit-reversed index, so its scramble starts from the index itself.
  return {fraction_from_bits(owen_scramble_reversed(index, static_cast<uint32_t>(seeds))),
          fraction_from_bits(owen_scramble_reversed(sobol_dimension1_reversed(index), static_cast<uint32_t>(seeds >> 32)))};
}

}  // namespace mcrt
