// What the camera sees of emitters: the film's emitter fraction (the emitter mask's data) and
// integrator.hide_emitters, which blanks emission found by camera rays and nothing else.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "render/render_test_support.h"

namespace mcrt {
namespace {

using testing::render_job;

constexpr double kSigmas = 4.0;

// The Cornell box light's emission: emissiveFactor x KHR_materials_emissive_strength 17; the
// loader's float rounding of it is within the tests' 1e-5 relative tolerance.
const glm::dvec3 kLightRadiance = glm::dvec3(1.0, 0.7058823529411765, 0.23529411764705882) * 17.0;

nlohmann::json cornell_job(bool hide_emitters, int seed, bool nee = true) {
  return {{"scene", "configs/scenes/cornell-box.gltf"},
          {"resolution", {32, 32}},
          {"spp", 16},
          {"seed", seed},
          {"integrator", {{"hide_emitters", hide_emitters}, {"nee", nee}}}};
}

TEST(HideEmitters, RemovesExactlyTheEmissionCameraRaysFind) {
  // Same seed, same samples: a camera sample on the light loses its Le and keeps what the light's
  // surface (base colour 0.73) reflects; every other sample, NEE and BSDF-found light after a
  // bounce included, is the same path. So each pixel's mean drops by exactly fraction x Le.
  const testing::Rendered shown = render_job(cornell_job(false, 3));
  const testing::Rendered hidden = render_job(cornell_job(true, 3));
  int light_pixels = 0, outline_pixels = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const PixelStats a = shown.film.pixel_stats(x, y), b = hidden.film.pixel_stats(x, y);
      ASSERT_EQ(a.emitter_fraction, b.emitter_fraction) << "the mask does not depend on hiding";
      light_pixels += a.emitter_fraction == 1.0;
      outline_pixels += a.emitter_fraction > 0.0 && a.emitter_fraction < 1.0;
      for (int c = 0; c < 3; ++c) {
        const double expected = a.mean[c] - a.emitter_fraction * kLightRadiance[c];
        EXPECT_NEAR(b.mean[c], expected, 1e-5 * kLightRadiance[c]) << x << "," << y << " channel " << c;
        if (a.emitter_fraction == 0.0) {
          EXPECT_EQ(b.mean[c], a.mean[c]) << x << "," << y;
        }
      }
      if (a.emitter_fraction == 1.0) {
        EXPECT_LT(b.mean.x, 1.0) << "only reflection is left at " << x << "," << y;
      }
    }
  EXPECT_GT(light_pixels, 0);
  EXPECT_GT(outline_pixels, 0);
}

TEST(HideEmitters, KeepsTheExpectedValueOfPixelsThatSeeNoLight) {
  // Independent seeds: the mean over the pixels that see no emitter agrees within 4 standard
  // errors (per-pixel variances of the mean, pixels independent). Without NEE all direct light
  // is emission found by BSDF-sampled rays, so hiding it there would be a gross bias.
  for (bool nee : {true, false}) {
    const testing::Rendered shown = render_job(cornell_job(false, 11, nee));
    const testing::Rendered hidden = render_job(cornell_job(true, 12, nee));
    for (int c = 0; c < 3; ++c) {
      double difference = 0.0, variance = 0.0;
      int n = 0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          const PixelStats a = shown.film.pixel_stats(x, y), b = hidden.film.pixel_stats(x, y);
          if (a.emitter_fraction > 0.0 || b.emitter_fraction > 0.0) continue;
          difference += b.mean[c] - a.mean[c];
          variance += a.variance_of_mean[c] + b.variance_of_mean[c];
          ++n;
        }
      ASSERT_GT(n, 900);
      EXPECT_NEAR(difference / n, 0.0, kSigmas * std::sqrt(variance) / n) << "channel " << c << " nee " << nee;
    }
  }
}

TEST(HideEmitters, HidesTheBackgroundFromCameraRaysOnly) {
  // The white furnace (a Lambertian sphere of albedo 0.8 under a constant background 0.5, cosine
  // sampling: every estimate exact): hidden, the background the camera sees is black, the sphere
  // still reflects 0.8 x 0.5, because its bounce rays find the background.
  const testing::Rendered r = render_job({{"scene", "configs/scenes/furnace.gltf"},
                                          {"resolution", {24, 24}},
                                          {"spp", 16},
                                          {"background", {0.5, 0.5, 0.5}},
                                          {"integrator", {{"hide_emitters", true}, {"roulette", {{"mode", "off"}}}}}});
  int background_pixels = 0, sphere_pixels = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const PixelStats s = r.film.pixel_stats(x, y);
      if (s.emitter_fraction == 1.0) {
        ++background_pixels;
        EXPECT_EQ(s.mean.x, 0.0) << x << "," << y;
      } else if (s.emitter_fraction == 0.0) {
        ++sphere_pixels;
        EXPECT_EQ(s.mean.x, double(0.8f * 0.5f)) << x << "," << y;
      }
    }
  EXPECT_GT(background_pixels, 50);
  EXPECT_GT(sphere_pixels, 50);
}

TEST(HideEmitters, ImageIsBitIdenticalAtAnyThreadCount) {
  const Image one = render_job(cornell_job(true, 5), 1).film.to_image(true);
  for (unsigned threads : {2u, 3u}) {
    const Image other = render_job(cornell_job(true, 5), threads).film.to_image(true);
    ASSERT_EQ(one.data.size(), other.data.size());
    EXPECT_EQ(0, std::memcmp(one.data.data(), other.data.data(), one.data.size() * sizeof(float)))
        << threads << " threads";
  }
}

}  // namespace
}  // namespace mcrt
