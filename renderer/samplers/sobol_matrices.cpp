#include "samplers/sobol_matrices.h"

#include <array>

#include "samplers/owen_scrambling.h"

namespace mcrt {
namespace {

// Column k (0-based) of a matrix is the direction number v_{k+1} = m_{k+1} / 2^{k+1} as a
// 32-bit fraction. The m_k beyond the initial ones follow Joe & Kuo's recurrence
//   m_k = 2 a_1 m_{k-1} ^ 2^2 a_2 m_{k-2} ^ ... ^ 2^{s-1} a_{s-1} m_{k-s+1} ^ 2^s m_{k-s} ^ m_{k-s},
// exact in 64 bits because m_k < 2^k. Columns past 32 keep their 32 leading bits.
SobolMatrices build_sobol_matrices() {
  SobolMatrices matrices{};
  for (uint32_t dimension = 0; dimension < kSobolDimensions; ++dimension) {
    std::array<uint64_t, kSobolIndexBits + 1> m{};  // m[k] for k = 1..64
    if (dimension == 0) {
      m.fill(1);  // van der Corput: V_k = 2^-k
    } else {
      const SobolDirectionNumbers& numbers = kSobolDirectionNumbers[dimension - 1];
      const int s = numbers.degree;
      for (int k = 1; k <= s && k <= kSobolIndexBits; ++k) m[k] = numbers.initial[k - 1];
      for (int k = s + 1; k <= kSobolIndexBits; ++k) {
        uint64_t value = m[k - s] ^ (m[k - s] << s);
        for (int j = 1; j < s; ++j) {
          if ((numbers.coefficients >> (s - 1 - j)) & 1u) value ^= m[k - j] << j;
        }
        m[k] = value;
      }
    }
    for (int k = 1; k <= kSobolIndexBits; ++k) {
      matrices[dimension][k - 1] =
          static_cast<uint32_t>(k <= 32 ? m[k] << (32 - k) : m[k] >> (k - 32));
    }
  }
  return matrices;
}

SobolMatrices reversed(SobolMatrices matrices) {
  for (auto& columns : matrices)
    for (uint32_t& column : columns) column = reverse_bits(column);
  return matrices;
}

SobolLowByteTable low_byte_points(const SobolMatrices& matrices) {
  SobolLowByteTable table{};
  for (uint32_t dimension = 0; dimension < kSobolDimensions; ++dimension)
    for (uint32_t index = 0; index < 256; ++index) table[dimension][index] = columns_times_index(matrices[dimension], index);
  return table;
}

SobolByteTables byte_points(const SobolColumns& columns) {
  SobolByteTables tables{};
  for (int byte = 0; byte < 8; ++byte)
    for (uint32_t value = 0; value < 256; ++value) tables[byte][value] = columns_times_index(columns, value, 8 * byte);
  return tables;
}

}  // namespace

const SobolMatrices kSobolMatrices = build_sobol_matrices();
const SobolMatrices kSobolMatricesReversed = reversed(kSobolMatrices);
const SobolLowByteTable kSobolLowByteReversed = low_byte_points(kSobolMatricesReversed);
const SobolByteTables kSobolDimension1ByteReversed = byte_points(kSobolMatricesReversed[1]);

}  // namespace mcrt
