// End to end on configs/scenes/multi-light.gltf, three lights of unequal power per area: light
// sampling alone (NEE without MIS) and BSDF sampling alone estimate the same image. A light
// picked by one rule while its pdf follows another biases only light sampling, and only where
// lights differ in power per area, which no other shipped scene has. The comparison is per
// region of the image, not of its mean: picking lights uniformly with power-based pdfs scales
// each light's contribution by (1/n) / P(light), which averages out over an image that sees
// every light alike, but not near any one of them. Fixed seeds; 4 standard errors over the
// 12 comparisons (the image's quarters x 3 channels) keep a chance failure below 1e-3.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "render/render_test_support.h"

namespace mcrt {
namespace {

TEST(MultiLight, LightSamplingAloneEqualsBsdfSamplingAlonePerRegion) {
  constexpr int kSize = 16, kRegion = 8;
  nlohmann::json job = {{"scene", "configs/scenes/multi-light.gltf"}, {"resolution", {kSize, kSize}}, {"spp", 1024}};
  job["integrator"] = {{"max_depth", 1}, {"nee", false}};
  job["seed"] = 1;
  const testing::Rendered bsdf_only = testing::render_job(job);
  job["integrator"] = {{"max_depth", 1}, {"nee", true}, {"mis", false}};
  job["spp"] = 64;  // light sampling is far less noisy here
  job["seed"] = 2;
  const testing::Rendered light_only = testing::render_job(job);
  double largest = 0.0;
  for (int y = 0; y < kSize; y += kRegion)
    for (int x = 0; x < kSize; x += kRegion)
      for (int c = 0; c < 3; ++c) {
        const testing::ImageMean a = testing::region_mean(light_only.film, c, x, y, x + kRegion, y + kRegion);
        const testing::ImageMean b = testing::region_mean(bsdf_only.film, c, x, y, x + kRegion, y + kRegion);
        ASSERT_GT(b.standard_error, 0.0) << x << "," << y;  // every region sees lit floor
        const double sigmas = std::abs(a.mean - b.mean) / std::hypot(a.standard_error, b.standard_error);
        largest = std::max(largest, sigmas);
        EXPECT_LE(sigmas, 4.0) << "region " << x << "," << y << " channel " << c << ": light sampling " << a.mean
                               << " +- " << a.standard_error << ", BSDF sampling " << b.mean << " +- "
                               << b.standard_error;
      }
  RecordProperty("largest_difference_in_standard_errors", std::to_string(largest));
}

}  // namespace
}  // namespace mcrt
