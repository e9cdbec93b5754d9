// What sampler.h promises of every sampler: values in [0, 1), a pure function of its inputs,
// any sample index, and (where randomized) different points in different pixels.
#include <gtest/gtest.h>

#include "samplers/sampler_test_util.h"

namespace mcrt {
namespace {

using testing::sampler_from;

const char* const kAllSpecs[] = {
    R"({"type": "independent"})",   R"({"type": "stratified"})", R"({"type": "multijitter"})",
    R"({"type": "latin-hypercube"})", R"({"type": "halton", "randomize": "none"})",
    R"({"type": "halton", "randomize": "permute-digits"})",
    R"({"type": "halton", "randomize": "owen"})",
    R"({"type": "hammersley", "randomize": "none"})",
    R"({"type": "hammersley", "randomize": "permute-digits"})",
    R"({"type": "hammersley", "randomize": "owen"})", R"({"type": "sobol", "randomize": "none"})",
    R"({"type": "sobol", "randomize": "xor-shift"})", R"({"type": "sobol", "randomize": "owen"})",
    R"({"type": "zsobol"})", R"({"type": "padded-sobol"})"};

bool is_deterministic(const std::string& spec) { return spec.find("\"none\"") != std::string::npos; }

TEST(SamplerContract, ValuesInUnitIntervalForAnyIndexAndDimension) {
  for (const char* spec : kAllSpecs) {
    const auto sampler = sampler_from(spec, 12, 7);
    for (uint32_t index : {0u, 1u, 11u, 12u, 1000u, 0xfffffffeu, 0xffffffffu}) {
      for (uint32_t dimension : {0u, 1u, 5u, 127u, 128u, 1023u, 1024u, 5000u}) {
        const PixelSample s{3, 16383, index};
        const double v = sampler->get_1d(s, dimension);
        const glm::dvec2 p = sampler->get_2d(s, dimension);
        ASSERT_TRUE(v >= 0.0 && v < 1.0) << spec << " i=" << index << " d=" << dimension;
        ASSERT_TRUE(p.x >= 0.0 && p.x < 1.0 && p.y >= 0.0 && p.y < 1.0) << spec;
      }
    }
  }
}

TEST(SamplerContract, PureFunctionOfItsInputs) {
  for (const char* spec : kAllSpecs) {
    const auto first = sampler_from(spec, 16, 42);
    const auto second = sampler_from(spec, 16, 42);
    for (uint32_t i = 0; i < 40; ++i) {
      const PixelSample s{i % 7, i / 7, i};
      EXPECT_EQ(first->get_1d(s, i % 9), second->get_1d(s, i % 9)) << spec;
      EXPECT_EQ(first->get_2d(s, 2), second->get_2d(s, 2)) << spec;
    }
  }
}

// Also past every sampler's table (Sobol's 128 dimensions, Halton's 1024 primes), where the
// padded dimensions of a randomized sampler must still be keyed by the pixel.
TEST(SamplerContract, RandomizedSamplersDifferAcrossPixelsAndSeeds) {
  for (const char* spec : kAllSpecs) {
    const auto sampler = sampler_from(spec, 16, 1);
    const auto other_seed = sampler_from(spec, 16, 2);
    for (uint32_t dimension : {0u, 2048u}) {
      int same_across_pixels = 0, same_across_seeds = 0;
      for (uint32_t i = 0; i < 16; ++i) {
        same_across_pixels += sampler->get_2d({0, 0, i}, dimension) == sampler->get_2d({1, 0, i}, dimension);
        same_across_seeds += sampler->get_2d({0, 0, i}, dimension) == other_seed->get_2d({0, 0, i}, dimension);
      }
      if (is_deterministic(spec)) {
        EXPECT_EQ(same_across_pixels, 16) << spec << " dim " << dimension << ": `none` is the same everywhere";
      } else {
        EXPECT_EQ(same_across_pixels, 0) << spec << " dim " << dimension;
        EXPECT_EQ(same_across_seeds, 0) << spec << " dim " << dimension;
      }
    }
  }
}

TEST(SamplerContract, SetsAfterTheFirstAreNewPoints) {
  for (const char* spec : kAllSpecs) {
    const auto sampler = sampler_from(spec, 8, 3);
    for (uint32_t i = 0; i < 8; ++i) {
      EXPECT_NE(sampler->get_2d({0, 0, i}, 0), sampler->get_2d({0, 0, i + 8}, 0)) << spec;
    }
  }
}

}  // namespace
}  // namespace mcrt
