// Randomized samplers beyond their mean. At a fixed sample index, over many seeds, a randomized
// sampler's point must be uniform in every dimension and its dimensions independent: a sampler
// can keep E[u] and E[x y] right and still be far from uniform at one index, which a render of
// one sample per pixel, or the first samples adaptive sampling takes, then gets wrong.
//
// Checked for every randomized sampler at indices 0, 1, 7, 15 (of a set of 16) and 21 (the
// second set):
// - Pearson's chi-square of each coordinate on 16 bins, and of pairs on 8 x 8 bins, both of one
//   get_2d call and across calls, over 4096 seeds; a pass at p >= kSignificance = 1e-6 (about a
//   thousand such tests: a family-wise false alarm near 1e-3);
// - E[u] = 1/2 and E[u^2] = 1/3 within kMomentSigmas = 5 standard errors (Var u = 1/12,
//   Var u^2 = 4/45);
// - one point's estimate of an integral has the Monte Carlo mean I and variance sigma^2
//   (kSigmas = 4 standard errors, the variance's from the sample's fourth moment);
// - N points' variance against theory: sigma^2 / N for independent points; for jittered points
//   on x y the exact stratified variance sum_cells Var_cell / N^2; for the rest at most twice
//   sigma^2 / N (Owen 1997: a scrambled (0, m, 2)-net in base 2 is within (b / (b - 1))^(s - 1)
//   = 2 of Monte Carlo; stratification and Latin hypercubes are within N / (N - 1));
// - the published rates between 16 and 256 points: jittered points and Owen-scrambled nets on
//   the disk's curved edge N^-1.5 (Mitchell 1996; Owen 1997), jittered points on a smooth
//   integrand N^-2, Owen-scrambled nets N^-3 up to log factors (Owen 1997), each as a slope of
//   log variance within a margin stated below.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "render/chi_square_test_support.h"
#include "samplers/integrands.h"
#include "samplers/sampler_test_util.h"

namespace mcrt {
namespace {

using testing::sampler_from;

constexpr uint32_t kSetSize = 16;
constexpr uint32_t kSeeds = 4096;
constexpr double kSignificance = 1e-6;
constexpr double kMomentSigmas = 5.0;
constexpr double kSigmas = 4.0;
const uint32_t kIndices[] = {0, 1, 7, 15, 21};

const char* const kRandomizedSpecs[] = {
    R"({"type": "independent"})", R"({"type": "stratified"})", R"({"type": "multijitter"})",
    R"({"type": "latin-hypercube"})", R"({"type": "halton", "randomize": "permute-digits"})",
    R"({"type": "halton", "randomize": "owen"})", R"({"type": "hammersley", "randomize": "permute-digits"})",
    R"({"type": "hammersley", "randomize": "owen"})", R"({"type": "sobol", "randomize": "xor-shift"})",
    R"({"type": "sobol", "randomize": "owen"})", R"({"type": "zsobol"})", R"({"type": "padded-sobol"})"};

bool is_hammersley(const std::string& spec) { return spec.find("hammersley") != std::string::npos; }

// Coordinates 0-7 of sample `index` in pixel (3, 5), as the integrator asks for them: get_2d at
// dimensions 0, 2, 4, 6. Hammersley's dimension 0 is (index + u) / N by design: it is taken
// back to u, which must be uniform.
std::vector<double> coordinates(const Sampler& sampler, uint32_t index, bool hammersley) {
  std::vector<double> u;
  for (uint32_t d = 0; d < 8; d += 2) {
    const glm::dvec2 p = sampler.get_2d({3, 5, index}, d);
    u.push_back(p.x);
    u.push_back(p.y);
  }
  if (hammersley) u[0] = u[0] * kSetSize - double(index % kSetSize);
  return u;
}

// seeds x 8 coordinates of one sampler at one index.
std::vector<std::vector<double>> points_over_seeds(const std::string& spec, uint32_t index) {
  std::vector<std::vector<double>> points;
  for (uint32_t seed = 0; seed < kSeeds; ++seed)
    points.push_back(coordinates(*sampler_from(spec, kSetSize, 1000 + seed), index, is_hammersley(spec)));
  return points;
}

testing::ChiSquareResult uniformity(const std::vector<std::vector<double>>& points, int a, int b, int bins) {
  std::vector<double> observed(size_t(bins) * (b < 0 ? 1 : bins), 0.0);
  for (const auto& u : points) {
    const int i = std::min(bins - 1, int(u[a] * bins));
    const int j = b < 0 ? 0 : std::min(bins - 1, int(u[b] * bins));
    observed[size_t(j) * bins + i] += 1.0;
  }
  const std::vector<double> expected(observed.size(), double(points.size()) / observed.size());
  return testing::chi_square_test(observed, expected);
}

TEST(SamplerDistribution, EachCoordinateIsUniformAtFixedIndicesOverSeeds) {
  for (const char* spec : kRandomizedSpecs)
    for (uint32_t index : kIndices) {
      const auto points = points_over_seeds(spec, index);
      for (int d = 0; d < 8; ++d) {
        const testing::ChiSquareResult chi = uniformity(points, d, -1, 16);
        EXPECT_GE(chi.p_value, kSignificance)
            << spec << " index " << index << " dimension " << d << ": " << chi.describe();
        double sum = 0.0, sum_squares = 0.0;
        for (const auto& u : points) {
          sum += u[d];
          sum_squares += u[d] * u[d];
        }
        EXPECT_NEAR(sum / kSeeds, 0.5, kMomentSigmas * std::sqrt(1.0 / 12.0 / kSeeds))
            << spec << " index " << index << " dimension " << d << ": E[u]";
        EXPECT_NEAR(sum_squares / kSeeds, 1.0 / 3.0, kMomentSigmas * std::sqrt(4.0 / 45.0 / kSeeds))
            << spec << " index " << index << " dimension " << d << ": E[u^2]";
      }
    }
}

TEST(SamplerDistribution, PairsOfCoordinatesAreIndependentAtFixedIndicesOverSeeds) {
  // The pairs of one get_2d call, and pairs across calls (pixel with BSDF, light with roulette).
  const int pairs[][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {0, 5}, {3, 6}, {1, 4}};
  for (const char* spec : kRandomizedSpecs)
    for (uint32_t index : kIndices) {
      const auto points = points_over_seeds(spec, index);
      for (const auto& [a, b] : pairs) {
        const testing::ChiSquareResult chi = uniformity(points, a, b, 8);
        EXPECT_GE(chi.p_value, kSignificance)
            << spec << " index " << index << " dimensions " << a << ", " << b << ": " << chi.describe();
      }
    }
}

// The disk's indicator and x y, on the coordinates (u_a, u_b): I and sigma^2 of one point.
struct KnownIntegrand {
  const char* name;
  double exact;
  double variance;
};
const KnownIntegrand kDisk{"disk", M_PI / 4.0, M_PI / 4.0 * (1.0 - M_PI / 4.0)};
const KnownIntegrand kBilinear{"bilinear", 0.25, 1.0 / 9.0 - 1.0 / 16.0};

TEST(SamplerDistribution, OnePointEstimatesHaveTheMonteCarloMeanAndVariance) {
  for (const char* spec : kRandomizedSpecs)
    for (uint32_t index : kIndices) {
      const auto points = points_over_seeds(spec, index);
      for (int a : {0, 2, 4})
        for (const KnownIntegrand& known : {kDisk, kBilinear}) {
          const Integrand& integrand = *find_integrand(known.name);
          std::vector<double> values;
          double mean = 0.0;
          for (const auto& u : points) {
            const double x[2] = {u[a], u[a + 1]};
            values.push_back(integrand.evaluate(x));
            mean += values.back() / kSeeds;
          }
          double m2 = 0.0, m4 = 0.0;
          for (double v : values) {
            m2 += (v - mean) * (v - mean) / (kSeeds - 1);
            m4 += std::pow(v - mean, 4) / kSeeds;
          }
          const std::string where = std::string(spec) + " index " + std::to_string(index) + " dimensions " +
                                    std::to_string(a) + "-" + std::to_string(a + 1) + " " + known.name;
          EXPECT_NEAR(mean, known.exact, kSigmas * std::sqrt(known.variance / kSeeds)) << where << ": mean";
          EXPECT_NEAR(m2, known.variance, kSigmas * std::sqrt(std::max(m4 - m2 * m2, 1e-12) / kSeeds))
              << where << ": variance";
        }
    }
}

// The variance of the N-point jittered estimate of x y on a w x h grid: each cell's
// Var(x y) = E[x^2] E[y^2] - E[x]^2 E[y]^2, summed over the cells, over N^2.
double jittered_bilinear_variance(uint32_t columns, uint32_t rows) {
  const auto moments = [](double a, double width) {
    const double b = a + width;
    return std::pair<double, double>((a + b) / 2.0, (b * b * b - a * a * a) / (3.0 * width));
  };
  double sum = 0.0;
  for (uint32_t i = 0; i < columns; ++i)
    for (uint32_t j = 0; j < rows; ++j) {
      const auto [ex, ex2] = moments(double(i) / columns, 1.0 / columns);
      const auto [ey, ey2] = moments(double(j) / rows, 1.0 / rows);
      sum += ex2 * ey2 - ex * ex * ey * ey;
    }
  const double n = double(columns) * rows;
  return sum / (n * n);
}

IntegrationError n_point_error(const char* spec, const KnownIntegrand& known, uint32_t count) {
  return integration_error(*find_integrand(known.name), nlohmann::json::parse(spec), count, count > 64 ? 1024 : 2048,
                           77, {5, 2, 0});
}

TEST(SamplerDistribution, IndependentPointsHaveVarianceSigmaSquaredOverN) {
  for (uint32_t n : {16u, 256u})
    for (const KnownIntegrand& known : {kDisk, kBilinear}) {
      const IntegrationError e = n_point_error(R"({"type": "independent"})", known, n);
      EXPECT_NEAR(e.mean_squared_error, known.variance / n, kSigmas * e.standard_error) << known.name << " N " << n;
    }
}

TEST(SamplerDistribution, JitteredPointsHaveTheStratifiedVarianceOnASmoothIntegrand) {
  for (auto [n, side] : {std::pair<uint32_t, uint32_t>{16, 4}, {64, 8}, {256, 16}}) {
    const IntegrationError e = n_point_error(R"({"type": "stratified"})", kBilinear, n);
    EXPECT_NEAR(e.mean_squared_error, jittered_bilinear_variance(side, side), kSigmas * e.standard_error) << "N " << n;
  }
}

TEST(SamplerDistribution, NoRandomizedSamplerIsMuchWorseThanMonteCarlo) {
  for (const char* spec : kRandomizedSpecs)
    for (uint32_t n : {16u, 256u})
      for (const KnownIntegrand& known : {kDisk, kBilinear}) {
        const IntegrationError e = n_point_error(spec, known, n);
        EXPECT_LE(e.mean_squared_error, 2.0 * known.variance / n + kSigmas * e.standard_error)
            << spec << " " << known.name << " N " << n;
      }
}

// The slope of log variance from 16 to 256 points. The rates are asymptotic: at these counts
// the measured slopes lie within `margin` of them (with the slope's own standard error, from
// the two variances' relative errors, added kSigmas times).
void expect_rate(const char* spec, const KnownIntegrand& known, double rate, double margin) {
  const IntegrationError small = n_point_error(spec, known, 16), large = n_point_error(spec, known, 256);
  const double slope = std::log(large.mean_squared_error / small.mean_squared_error) / std::log(16.0);
  const double slope_error = std::hypot(small.standard_error / small.mean_squared_error,
                                        large.standard_error / large.mean_squared_error) / std::log(16.0);
  EXPECT_NEAR(slope, rate, margin + kSigmas * slope_error) << spec << " " << known.name;
}

TEST(SamplerDistribution, JitteredAndScrambledNetsConvergeAtTheirPublishedRates) {
  expect_rate(R"({"type": "stratified"})", kDisk, -1.5, 0.2);      // a curved edge: N^-1.5 (Mitchell 1996)
  expect_rate(R"({"type": "stratified"})", kBilinear, -2.0, 0.2);  // smooth: N^-(1 + 2/d), d = 2
  expect_rate(R"({"type": "multijitter"})", kDisk, -1.5, 0.2);     // jittered in 2D as well
  // Fully Owen-scrambled (0, m, 2)-nets. (Hammersley's x is (i + u) / N, jittered, not
  // scrambled: it is not in this group; measured, it falls as N^-2 on x y.)
  for (const char* spec : {R"({"type": "sobol", "randomize": "owen"})", R"({"type": "padded-sobol"})",
                           R"({"type": "zsobol"})"}) {
    expect_rate(spec, kDisk, -1.5, 0.2);      // on a curved edge: N^-1.5
    expect_rate(spec, kBilinear, -3.0, 0.3);  // smooth: N^-3 (log N)^(s-1), Owen 1997
  }
  expect_rate(R"({"type": "independent"})", kDisk, -1.0, 0.05);
}

}  // namespace
}  // namespace mcrt
