#include "samplers/padded_sobol_sampler.h"

#include "samplers/owen_scrambling.h"
#include "samplers/sample_keys.h"
#include "samplers/scrambled_sobol_pair.h"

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
  return owen_scrambled_sobol_pair(shuffle(s.index, key), derived_key(key, 0));
}

}  // namespace mcrt
