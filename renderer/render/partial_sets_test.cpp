// Partial sample sets. Adaptive sampling gives a pixel any number of samples, so the samplers
// designed for a count N = spp are used on the first k < N points of a set (the pilot) and on
// a full set plus part of the next. Each sampler the job accepts with "adaptive" must be
// unbiased there; the others must be refused by the job parser, and the test shows that
// refusal is needed. Unrandomized `none` sequences are left out: they have no randomization
// to be unbiased over (their error is the sequence's discrepancy, which the qmc studies measure).
#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "render/job.h"
#include "samplers/sampler.h"
#include "util/input_error.h"

namespace mcrt {
namespace {

constexpr uint32_t kSetSize = 16;  // spp
constexpr uint32_t kPixels = 128;  // independent randomizations per check
constexpr uint32_t kDimensions = 48;
// 3 x (48 + 24 x 3) = 360 checks per sampler, ~3600 in all: 5 standard errors keeps a chance
// failure of any of them near 1e-2 (Bonferroni, t with 127 dof), while a sampler that puts its
// first k points in the first k/N of a dimension is off by tens of standard errors.
constexpr double kSigmas = 5.0;

// The mean over pixels of each pixel's average of f over its samples [0, count), against the
// exact mean, in standard errors of the pixel-to-pixel spread.
template <typename F>
double mean_error_in_sigmas(uint32_t count, double exact, F&& f) {
  double sum = 0.0, sum_squares = 0.0;
  for (uint32_t p = 0; p < kPixels; ++p) {
    double estimate = 0.0;
    for (uint32_t i = 0; i < count; ++i) estimate += f(PixelSample{p % 16, p / 16, i});
    estimate /= count;
    sum += estimate;
    sum_squares += estimate * estimate;
  }
  const double mean = sum / kPixels;
  const double variance = std::max(0.0, (sum_squares - kPixels * mean * mean) / (kPixels - 1));
  return std::abs(mean - exact) / std::sqrt(variance / kPixels);
}

// Empty if the sampler's prefixes of k samples are unbiased for u in every dimension (get_1d)
// and for x, y and x y of every 2D request (get_2d); else the first failure.
std::string partial_set_bias(const Sampler& sampler) {
  for (uint32_t count : {1u, 3u, 7u, kSetSize + 5}) {
    for (uint32_t d = 0; d < kDimensions; ++d) {
      std::ostringstream failure;
      failure << count << " samples, dimension " << d;
      const double one = mean_error_in_sigmas(count, 0.5, [&](const PixelSample& s) { return sampler.get_1d(s, d); });
      if (!(one <= kSigmas)) return failure.str() + ", get_1d: " + std::to_string(one) + " sigma";
      if (d % 2) continue;
      const double x = mean_error_in_sigmas(count, 0.5, [&](const PixelSample& s) { return sampler.get_2d(s, d).x; });
      const double y = mean_error_in_sigmas(count, 0.5, [&](const PixelSample& s) { return sampler.get_2d(s, d).y; });
      const double xy = mean_error_in_sigmas(count, 0.25, [&](const PixelSample& s) {
        const glm::dvec2 p = sampler.get_2d(s, d);
        return p.x * p.y;
      });
      if (!(std::max({x, y, xy}) <= kSigmas))
        return failure.str() + ", get_2d x/y/xy: " + std::to_string(x) + "/" + std::to_string(y) + "/" +
               std::to_string(xy) + " sigma";
    }
  }
  return "";
}

TEST(PartialSampleSets, EverySamplerIsUnbiasedOnPartialSetsOrRefusedForAdaptive) {
  int accepted = 0, refused = 0;
  for (const char* spec :
       {R"({"type": "independent"})", R"({"type": "stratified"})", R"({"type": "multijitter"})",
        R"({"type": "latin-hypercube"})",
        R"({"type": "halton", "randomize": "permute-digits"})", R"({"type": "halton", "randomize": "owen"})",
        R"({"type": "hammersley", "randomize": "permute-digits"})", R"({"type": "hammersley", "randomize": "owen"})",
        R"({"type": "sobol", "randomize": "xor-shift"})", R"({"type": "sobol", "randomize": "owen"})",
        R"({"type": "zsobol"})", R"({"type": "padded-sobol"})"}) {
    const nlohmann::json sampler_spec = nlohmann::json::parse(spec);
    const std::string bias = partial_set_bias(*make_sampler(sampler_spec, "sampler", kSetSize, 9));
    bool accepts_adaptive = true;
    try {
      parse_job({{"scene", "configs/scenes/cornell-box.gltf"},
                 {"spp", kSetSize},
                 {"sampler", sampler_spec},
                 {"adaptive", {{"pilot_spp", 4}}}});
    } catch (const InputError& e) {
      accepts_adaptive = false;
      EXPECT_EQ(e.where(), "sampler.type") << spec;
    }
    if (accepts_adaptive) {
      ++accepted;
      EXPECT_EQ(bias, "") << spec << " is biased on partial sets but accepted for adaptive sampling";
    } else {
      ++refused;
      EXPECT_NE(bias, "") << spec << " is refused for adaptive sampling but unbiased on partial sets";
    }
  }
  EXPECT_GE(accepted, 8);  // the refusal is the exception
  EXPECT_GE(refused, 1);
}

TEST(PartialSampleSets, UnrandomizedHammersleyIsRefusedForAdaptiveToo) {
  EXPECT_THROW(parse_job({{"scene", "configs/scenes/cornell-box.gltf"},
                          {"spp", kSetSize},
                          {"sampler", {{"type", "hammersley"}, {"randomize", "none"}}},
                          {"adaptive", {{"pilot_spp", 4}}}}),
               InputError);
}

}  // namespace
}  // namespace mcrt
