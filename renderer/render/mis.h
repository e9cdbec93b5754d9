#pragma once
// Multiple importance sampling weights (Veach and Guibas 1995). Its own header so that the
// weights can be tested by value (mis_test.cpp): swapping one heuristic for another moves both
// weights of a pair together and leaves the mean, so only a test of the numbers sees it.
namespace mcrt {

// The power heuristic with exponent 2: w = p^2 / (p^2 + q^2) for the technique that sampled
// with pdf p against the other's q. Needs p > 0 (the caller's sample came from p).
inline float power_heuristic(float pdf, float other_pdf) {
  const float a = pdf * pdf, b = other_pdf * other_pdf;
  return a / (a + b);
}

}  // namespace mcrt
