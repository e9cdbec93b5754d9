#pragma once
// The first two Sobol dimensions, a (0, 2)-sequence, at one index, each coordinate Owen-scrambled
// with one half of `seeds`: the point that zsobol and padded-sobol give a dimension pair once
// each has chosen the index its own way.
#include <cstdint>

#include <glm/vec2.hpp>

#include "samplers/owen_scrambling.h"
#include "samplers/sobol_matrices.h"
#include "samplers/unit_interval.h"

namespace mcrt {

inline glm::dvec2 owen_scrambled_sobol_pair(uint64_t index, uint64_t seeds) {
  // Sobol dimension 0 is the bit-reversed index, so its scramble starts from the index itself.
  return {fraction_from_bits(owen_scramble_reversed(static_cast<uint32_t>(index), static_cast<uint32_t>(seeds))),
          fraction_from_bits(
              owen_scramble_reversed(sobol_dimension1_reversed(index), static_cast<uint32_t>(seeds >> 32)))};
}

}  // namespace mcrt
