#pragma once
// Sobol generator matrices over GF(2), built once from the Joe-Kuo direction numbers, and the
// unscrambled Sobol point as 32-bit fixed point (Joe & Kuo 2008, "Notes on generating Sobol
// sequences", Eqs. 1-2; Bratley & Fox 1988).
#include <array>
#include <cstdint>

#include "samplers/sobol_direction_numbers.h"

namespace mcrt {

// Columns per matrix: sample indices up to 2^64 - 1 (ZSobol indices carry a Morton code too).
inline constexpr int kSobolIndexBits = 64;

using SobolColumns = std::array<uint32_t, kSobolIndexBits>;
using SobolMatrices = std::array<SobolColumns, kSobolDimensions>;

// The matrices and their bit-reversed columns, built during static initialization
// (sobol_matrices.cpp; no static initializer calls the functions below). Namespace-scope
// tables, not function-local statics: the functions below then inline into the samplers
// without a guard check and a call per value (6 % of a Cornell render's instructions with the
// Owen-scrambled Sobol sampler, docs/performance.md).
extern const SobolMatrices kSobolMatrices;
extern const SobolMatrices kSobolMatricesReversed;

// Dimension d's bit-reversed point for each index below 256, by dimension: the Owen-scrambled
// sampler's values at up to 256 spp in one look-up instead of up to 8 column steps (only the
// entries of the indices a render uses are touched: 64 bytes per dimension at 16 spp).
using SobolLowByteTable = std::array<std::array<uint32_t, 256>, kSobolDimensions>;
extern const SobolLowByteTable kSobolLowByteReversed;

// Sobol dimension 1's bit-reversed point for each byte value at each of the 8 byte positions of
// an index: the matrix is linear over GF(2), so a point is the xor of its index's bytes' points.
using SobolByteTables = std::array<std::array<uint32_t, 256>, 8>;
extern const SobolByteTables kSobolDimension1ByteReversed;

// The xor of columns[first + k] over the set bits k of `index`. Branch-free: the index bits
// are random, so a branch per bit would mispredict half the time.
inline uint32_t columns_times_index(const SobolColumns& columns, uint64_t index, int first = 0) {
  uint32_t bits = 0;
  for (int k = first; index != 0; index >>= 1, ++k) bits ^= columns[k] & (0u - static_cast<uint32_t>(index & 1u));
  return bits;
}

// Dimension `dimension` (< kSobolDimensions) of point `index`: the xor of the columns V_k for
// the set bits k of the index. Point 0 is the origin, as in SciPy's unscrambled Sobol.
inline uint32_t sobol_bits(uint64_t index, uint32_t dimension) {
  return columns_times_index(kSobolMatrices[dimension], index);
}

// reverse_bits(sobol_bits(index, dimension)), from bit-reversed columns: the form in which
// scrambling works (owen_scrambling.h), so scrambled dimensions skip one reversal.
inline uint32_t sobol_bits_reversed(uint64_t index, uint32_t dimension) {
  return kSobolLowByteReversed[dimension][index & 0xffu] ^
         columns_times_index(kSobolMatricesReversed[dimension], index >> 8, 8);
}

// sobol_bits_reversed(index, 1) by one look-up per byte instead of one column step per bit, for
// indices whose high bits are set (ZSobol's global indices, padded-sobol's shuffled ones).
inline uint32_t sobol_dimension1_reversed(uint64_t index) {
  uint32_t bits = 0;
  for (int byte = 0; index != 0; index >>= 8, ++byte) bits ^= kSobolDimension1ByteReversed[byte][index & 0xffu];
  return bits;
}

}  // namespace mcrt
