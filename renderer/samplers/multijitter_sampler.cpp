#include "samplers/multijitter_sampler.h"

#include <algorithm>
#include <bit>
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

// A pixel's samples are drawn one after another on one thread (render_image.cpp), and within a
// set of N they share the key of each 2D request and its sigma and tau: 2 of get_2d's 3
// permutations and 3 of its 4 hashes. So each thread keeps those of the set last seen per
// dimension, filled as they are first needed. Everything they are a function of is the tag,
// so a stale entry cannot be read whatever the access order: the memo changes the cost, never
// a value. Grids of more than kMemoStrata columns plus rows (N above 4096) are not kept.
constexpr uint32_t kMemoSlots = 64;  // one per dimension mod 64: a path's first 12 vertices
constexpr uint32_t kMemoStrata = 128;
constexpr uint16_t kUnknown = 0xffff;

struct SetTag {
  uint64_t seed_key;
  uint32_t count, x, y, dimension, set;
  bool operator==(const SetTag&) const = default;
};

struct SetMemo {
  SetTag tag;
  bool valid;
  uint64_t key;
  uint16_t strata[kMemoStrata];  // sigma of the m columns, then tau of the n rows
};

thread_local SetMemo set_memo[kMemoSlots];

}  // namespace

MultijitterSampler::MultijitterSampler(uint32_t samples_per_pixel, uint64_t seed)
    : count_(samples_per_pixel),
      columns_(column_count(samples_per_pixel)),
      rows_((samples_per_pixel + columns_.divisor() - 1) / columns_.divisor()),
      sample_order_(samples_per_pixel),
      column_order_(columns_.divisor()),
      row_order_(rows_),
      inverse_cells_(1.0 / (double(columns_.divisor()) * rows_)),
      inverse_count_(std::has_single_bit(samples_per_pixel) ? 1.0 / samples_per_pixel : 0.0),
      seed_key_(seed_key(seed)) {}

double MultijitterSampler::get_1d(const PixelSample& s, uint32_t dimension) const {
  const SetPosition position = set_position(s.index, count_);
  const uint64_t key = set_key(seed_key_, s, dimension, position.set);
  return jittered_stratum(position.within, count_.divisor(), key);
}

glm::dvec2 MultijitterSampler::get_2d(const PixelSample& s, uint32_t dimension) const {
  const SetPosition position = set_position(s.index, count_);
  const uint32_t columns = columns_.divisor();
  SetMemo* memo = nullptr;
  if (columns + rows_ <= kMemoStrata) {
    memo = &set_memo[dimension % kMemoSlots];
    const SetTag tag{seed_key_, count_.divisor(), s.x, s.y, dimension, position.set};
    if (!memo->valid || !(memo->tag == tag)) {
      memo->tag = tag;
      memo->valid = true;
      memo->key = set_key(seed_key_, s, dimension, position.set);
      std::fill_n(memo->strata, columns + rows_, kUnknown);
    }
  }
  const uint64_t key = memo ? memo->key : set_key(seed_key_, s, dimension, position.set);
  const uint32_t shuffled = sample_order_.element(position.within, key);
  // One hash jitters both axes: its high half as jittered_stratum does (so get_1d is y), its
  // low half x.
  const uint64_t jitter = derived_key(key, position.within);
  const double y_strata = shuffled + fraction_from_bits(static_cast<uint32_t>(jitter >> 32));
  // Multiplying by 1/N is exact when N is a power of two, so it gives the quotient's bits
  // without the division's latency, which was a sixth of this function's time.
  const double y = below_one(inverse_count_ > 0.0 ? y_strata * inverse_count_ : y_strata / count_.divisor());
  const uint32_t row = columns_.quotient(shuffled);
  const uint32_t column = shuffled - row * columns;
  uint32_t sigma = memo ? memo->strata[column] : kUnknown;
  if (sigma == kUnknown) sigma = column_order_.element(column, derived_key(key, kColumnsWord));
  uint32_t tau = memo ? memo->strata[columns + row] : kUnknown;
  if (tau == kUnknown) tau = row_order_.element(row, derived_key(key, kRowsWord));
  if (memo) {
    memo->strata[column] = static_cast<uint16_t>(sigma);
    memo->strata[columns + row] = static_cast<uint16_t>(tau);
  }
  const double x = (double(sigma) * rows_ + tau + fraction_from_bits(static_cast<uint32_t>(jitter))) * inverse_cells_;
  return {below_one(x), y};
}

}  // namespace mcrt
