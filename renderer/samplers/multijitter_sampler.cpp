#include "samplers/multijitter_sampler.h"

#include <cmath>

#include "samplers/hashed_permutation.h"
#include "samplers/sample_sets.h"
#include "samplers/unit_interval.h"

namespace mcrt {
namespace {

// The words under a set's key that key the column and row permutations: above every 32-bit
// sample position, whose words key the jitter.
constexpr uint64_t kColumnsWord = pack_words(1, 0);
constexpr uint64_t kRowsWord = pack_words(1, 1);

uint32_t column_count(uint32_t samples) { return static_cast<uint32_t>(std::sqrt(static_cast<double>(samples))); }

}  // namespace

MultijitterSampler::MultijitterSampler(uint32_t samples_per_pixel, uint64_t seed)
    : count_(samples_per_pixel),
      columns_(column_count(samples_per_pixel)),
      rows_((samples_per_pixel + columns_.divisor() - 1) / columns_.divisor()),
      sample_order_(samples_per_pixel),
      column_order_(columns_.divisor()),
      row_order_(rows_),
      inverse_cells_(1.0 / (double(columns_.divisor()) * rows_)),
      seed_key_(seed_key(seed)) {}

double MultijitterSampler::get_1d(const PixelSample& s, uint32_t dimension) const {
  const SetPosition position = set_position(s.index, count_);
  const uint64_t key = set_key(seed_key_, s, dimension, position.set);
  return jittered_stratum(position.within, count_.divisor(), key);
}

glm::dvec2 MultijitterSampler::get_2d(const PixelSample& s, uint32_t dimension) const {
  const SetPosition position = set_position(s.index, count_);
  const uint64_t key = set_key(seed_key_, s, dimension, position.set);
  const uint32_t shuffled = sample_order_.element(position.within, key);
  // One hash jitters both axes: its high half as jittered_stratum does (so get_1d is y), its
  // low half x.
  const uint64_t jitter = derived_key(key, position.within);
  const double y = below_one((shuffled + fraction_from_bits(static_cast<uint32_t>(jitter >> 32))) / count_.divisor());
  const uint32_t row = columns_.quotient(shuffled);
  const uint32_t column = shuffled - row * columns_.divisor();
  const uint32_t sigma = column_order_.element(column, derived_key(key, kColumnsWord));
  const uint32_t tau = row_order_.element(row, derived_key(key, kRowsWord));
  const double x = (double(sigma) * rows_ + tau + fraction_from_bits(static_cast<uint32_t>(jitter))) * inverse_cells_;
  return {below_one(x), y};
}

}  // namespace mcrt
