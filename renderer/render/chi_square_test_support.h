#pragma once
// Chi-square tests of sampling routines against the pdf they report, in the manner of
// Mitsuba 3's tests of BSDF and emitter sampling: sampled directions are histogrammed on a
// (cos theta, phi) grid of the sphere, each bin's expected count is the sample count times the
// integral of the reported pdf over the bin (midpoint quadrature; dω = d(cos theta) dphi, so
// the grid's bins have equal solid angle), bins expected to get fewer than 5 samples are
// pooled, and Pearson's statistic gives a p-value. Fixed seeds make every test repeatable; a
// routine passes when p >= kChiSquareSignificance.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace mcrt::testing {

inline constexpr double kChiSquareSignificance = 1e-4;

// Q(a, x) = Gamma(a, x) / Gamma(a), the regularized upper incomplete gamma function: by its
// power series for x < a + 1, else by its continued fraction (modified Lentz), as in Numerical
// Recipes, 3rd ed., Sec. 6.2. Relative accuracy ~1e-12, far below what a p-value needs.
inline double regularized_upper_gamma(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000 && std::abs(term) > std::abs(sum) * 1e-15; ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::max(0.0, 1.0 - sum * std::exp(log_prefactor));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return std::exp(log_prefactor) * h;
}

// P(X >= statistic) for X chi-square distributed with `dof` degrees of freedom.
inline double chi_square_upper_tail(double statistic, int dof) {
  return regularized_upper_gamma(0.5 * dof, 0.5 * statistic);
}

struct ChiSquareResult {
  double statistic = 0.0;
  int dof = 0;
  double p_value = 0.0;
  std::string problem;  // non-empty: samples where the pdf is zero, or too few bins to test

  bool passed() const { return problem.empty() && p_value >= kChiSquareSignificance; }
  std::string describe() const {
    std::ostringstream text;
    text << "chi2 " << statistic << " on " << dof << " dof, p = " << p_value << " " << problem;
    return text.str();
  }
};

// Pearson's test of `observed` against `expected` counts per bin. Bins expected to receive
// fewer than `min_expected` samples are pooled, smallest first, into bins of at least that
// expectation (the statistic is chi-square only where expected counts are not tiny). A sample
// in a bin whose expected count is essentially zero fails outright: the routine sampled where
// its pdf says it cannot.
inline ChiSquareResult chi_square_test(const std::vector<double>& observed, const std::vector<double>& expected,
                                       double min_expected = 5.0) {
  ChiSquareResult result;
  const double total = std::accumulate(observed.begin(), observed.end(), 0.0);
  std::vector<size_t> order(expected.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double pooled_observed = 0.0, pooled_expected = 0.0;
  int bins = 0;
  for (size_t i : order) {
    if (expected[i] < 1e-9 * total && observed[i] > 0.0) {
      result.problem = std::to_string(int(observed[i])) + " samples in bin " + std::to_string(i) +
                       " where the pdf integrates to ~0";
      return result;
    }
    if (expected[i] < min_expected) {
      pooled_observed += observed[i];
      pooled_expected += expected[i];
      if (pooled_expected < min_expected) continue;
      result.statistic += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected;
      pooled_observed = pooled_expected = 0.0;
    } else {
      result.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    }
    ++bins;
  }
  // What is left in the pool (less than min_expected in all) joins no bin: add it to the
  // statistic as its own bin only if it holds samples the pdf says are rare.
  if (pooled_expected > 0.0 || pooled_observed > 0.0) {
    result.statistic += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) /
                        std::max(pooled_expected, 1.0);
    ++bins;
  }
  result.dof = bins - 1;
  if (result.dof < 1) {
    result.problem = "fewer than two bins with enough expected samples";
    return result;
  }
  result.p_value = chi_square_upper_tail(result.statistic, result.dof);
  return result;
}

// The sphere of directions as a (cos theta, phi) grid around `axis`: cos theta in [-1, 1] in
// `cos_bins` rows, phi in [-pi, pi) in `phi_bins` columns, every bin of solid angle
// 4 pi / (cos_bins phi_bins). The basis is the test's own, independent of the renderer's Frame.
class DirectionGrid {
 public:
  DirectionGrid(const glm::dvec3& axis, int cos_bins, int phi_bins)
      : axis_(glm::normalize(axis)), cos_bins_(cos_bins), phi_bins_(phi_bins) {
    const glm::dvec3 helper = std::abs(axis_.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    tangent_ = glm::normalize(glm::cross(helper, axis_));
    bitangent_ = glm::cross(axis_, tangent_);
  }

  int size() const { return cos_bins_ * phi_bins_; }

  // The bin of unit `direction`, or -1 if it is not finite.
  int bin(const glm::dvec3& direction) const {
    const double cos_theta = glm::dot(direction, axis_);
    const double phi = std::atan2(glm::dot(direction, bitangent_), glm::dot(direction, tangent_));
    if (!std::isfinite(cos_theta) || !std::isfinite(phi)) return -1;
    const int row = std::clamp(int((cos_theta + 1.0) * 0.5 * cos_bins_), 0, cos_bins_ - 1);
    const int column = std::clamp(int((phi + kPiValue) / (2.0 * kPiValue) * phi_bins_), 0, phi_bins_ - 1);
    return row * phi_bins_ + column;
  }

  // The integral of `pdf` (per unit solid angle) over each bin, by the midpoint rule on
  // `sub` x `sub` points per bin. With `edge_sub` > 0, every bin where those points found a
  // nonzero pdf, and its 8 neighbours, is integrated again on `edge_sub` x `edge_sub` points:
  // a pdf with a small support (a light seen from afar) gets a fine quadrature at its edges,
  // which cut bins, without casting fine rays at the empty rest of the sphere.
  std::vector<double> bin_integrals(const std::function<double(const glm::dvec3&)>& pdf, int sub,
                                    int edge_sub = 0) const {
    std::vector<double> integrals(size());
    for (int b = 0; b < size(); ++b) integrals[b] = bin_integral(b / phi_bins_, b % phi_bins_, sub, pdf);
    if (edge_sub <= 0) return integrals;
    std::vector<double> refined = integrals;
    for (int row = 0; row < cos_bins_; ++row)
      for (int column = 0; column < phi_bins_; ++column) {
        bool near_support = false;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int r = row + dr, c = (column + dc + phi_bins_) % phi_bins_;  // phi wraps around
            near_support |= r >= 0 && r < cos_bins_ && integrals[r * phi_bins_ + c] > 0.0;
          }
        if (near_support) refined[row * phi_bins_ + column] = bin_integral(row, column, edge_sub, pdf);
      }
    return refined;
  }

 private:
  static constexpr double kPiValue = 3.14159265358979323846;

  double bin_integral(int row, int column, int sub, const std::function<double(const glm::dvec3&)>& pdf) const {
    const double cos_step = 2.0 / (cos_bins_ * sub), phi_step = 2.0 * kPiValue / (phi_bins_ * sub);
    double sum = 0.0;
    for (int i = 0; i < sub; ++i) {
      const double cos_theta = -1.0 + (row * sub + i + 0.5) * cos_step;
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
      for (int j = 0; j < sub; ++j) {
        const double phi = -kPiValue + (column * sub + j + 0.5) * phi_step;
        sum += pdf(sin_theta * (std::cos(phi) * tangent_ + std::sin(phi) * bitangent_) + cos_theta * axis_);
      }
    }
    return sum * cos_step * phi_step;
  }
  glm::dvec3 axis_, tangent_, bitangent_;
  int cos_bins_, phi_bins_;
};

// Samples `count` directions from `sample` (which returns false for a rejected sample; those
// count toward the total, as a sampler that rejects loses that probability) and tests their
// histogram on `grid` against `pdf`, integrated as bin_integrals(pdf, sub, edge_sub) does. Returns the test and, in `pdf_integral`, the quadrature of
// the pdf over the whole sphere.
inline ChiSquareResult chi_square_of_directions(const DirectionGrid& grid, int count,
                                                const std::function<bool(int, glm::dvec3&)>& sample,
                                                const std::function<double(const glm::dvec3&)>& pdf, int sub,
                                                double& pdf_integral, int edge_sub = 0) {
  std::vector<double> observed(grid.size(), 0.0);
  for (int i = 0; i < count; ++i) {
    glm::dvec3 direction;
    if (!sample(i, direction)) continue;
    const int b = grid.bin(direction);
    if (b < 0) {
      ChiSquareResult failed;
      failed.problem = "non-finite direction at sample " + std::to_string(i);
      return failed;
    }
    observed[b] += 1.0;
  }
  std::vector<double> expected = grid.bin_integrals(pdf, sub, edge_sub);
  pdf_integral = std::accumulate(expected.begin(), expected.end(), 0.0);
  for (double& e : expected) e *= count;
  return chi_square_test(observed, expected);
}

}  // namespace mcrt::testing
