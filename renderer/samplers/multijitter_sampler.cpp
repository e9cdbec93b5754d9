#include "samplers/multijitter_sampler.h"

#include <cmath>

#include "samplers/hashed_permutation.h"
#include "samplers/sample_sets.h"
#include "samplers/unit_interval.h"

namespace mcrt {
namespace {

// The words under a set's key that key its three permutations (sample order, columns, rows).
enum PermutationWord : uint64_t { kSampleOrder = 0, kColumns = 1, kRows = 2 };

uint32_t column_count(uint32_t samples) { return static_cast<uint32_t>(std::sqrt(static_cast<double>(samples))); }

}  // namespace

MultijitterSampler::MultijitterSampler(uint32_t samples_per_pixel, uint64_t seed)
    : count_(samples_per_pixel),
      columns_(column_count(samples_per_pixel)),
      rows_((samples_per_pixel + columns_.divisor() - 1) / columns_.divisor()),
      inverse_cells_(1.0 / (double(columns_.divisor()) * rows_)),
      seed_key_(seed_key(seed)) {}

double MultijitterSampler::get_1d(const PixelSample& s, uint32_t dimension) const {
  const SetPosition position = set_position(s.index, count_);
  const uint64_t key = set_key(seed_key_, s, dimension, position.set);
  return jittered_stratum(position.within, count_.divisor(), derived_key(key, kSampleOrder));
}

glm::dvec2 MultijitterSampler::get_2d(const PixelSample& s, uint32_t dimension) const {
  const SetPosition position = set_position(s.index, count_);
  const uint64_t key = set_key(seed_key_, s, dimension, position.set);
  const uint64_t order_key = derived_key(key, kSampleOrder);
  const uint32_t shuffled = permutation_element(position.within, count_.divisor(), order_key);
  // One hash jitters both axes: its high half as jittered_stratum does (so get_1d is y), its
  // low half x.
  const uint64_t jitter = derived_key(order_key, position.within);
  const double y = below_one((shuffled + fraction_from_bits(static_cast<uint32_t>(jitter >> 32))) / count_.divisor());
  const uint32_t row = columns_.quotient(shuffled);
  const uint32_t column = shuffled - row * columns_.divisor();
  const uint32_t sigma = permutation_element(column, columns_.divisor(), derived_key(key, kColumns));
  const uint32_t tau = permutation_element(row, rows_, derived_key(key, kRows));
  const double x = (double(sigma) * rows_ + tau + fraction_from_bits(static_cast<uint32_t>(jitter))) * inverse_cells_;
  return {below_one(x), y};
}

}  // namespace mcrt
