// End to end on configs/scenes/multi-light.gltf, three lights of unequal power per area: light
// sampling alone (NEE without MIS) and BSDF sampling alone estimate the same image. A light
// picked by one rule while its pdf follows another biases only light sampling, and only where
// lights differ in power per area, which no other shipped scene has. 4 standard errors,
// fixed seeds.
#include <cmath>

#include <gtest/gtest.h>

#include "render/render_test_support.h"

namespace mcrt {
namespace {

TEST(MultiLight, LightSamplingAloneEqualsBsdfSamplingAlone) {
  nlohmann::json job = {{"scene", "configs/scenes/multi-light.gltf"}, {"resolution", {16, 16}}, {"spp", 128}};
  job["integrator"] = {{"max_depth", 2}, {"nee", false}};
  job["seed"] = 1;
  const testing::Rendered bsdf_only = testing::render_job(job);
  job["integrator"] = {{"max_depth", 2}, {"nee", true}, {"mis", false}};
  job["seed"] = 2;
  const testing::Rendered light_only = testing::render_job(job);
  for (int c = 0; c < 3; ++c) {
    const testing::ImageMean a = testing::image_mean(light_only.film, c);
    const testing::ImageMean b = testing::image_mean(bsdf_only.film, c);
    EXPECT_GT(b.mean, 0.01) << "channel " << c;  // the floor is lit
    EXPECT_NEAR(a.mean, b.mean, 4.0 * std::hypot(a.standard_error, b.standard_error)) << "channel " << c;
  }
}

}  // namespace
}  // namespace mcrt
