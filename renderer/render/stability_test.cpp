// Numerical stability where renderers usually break: scene scale and distance from the origin
// (self-intersection, shadow acne, light leaks), broken geometry, very long paths, and
// accumulation over 10k samples.
#include <cmath>

#include <gtest/gtest.h>

#include "render/render_test_support.h"

namespace mcrt {
namespace {

using testing::image_mean;
using testing::render_job;

constexpr double kSigmas = 4.0;

nlohmann::json cornell_job(const std::string& scene) {
  return {{"scene", "configs/scenes/" + scene + ".gltf"}, {"resolution", {32, 32}}, {"spp", 64}, {"seed", 3}};
}

// Root mean square of the per-pixel standard error: the image's own noise level.
double noise_level(const Film& film) {
  double sum = 0.0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      for (int c = 0; c < 3; ++c) sum += film.pixel_stats(x, y).variance_of_mean[c];
  return std::sqrt(sum / (3.0 * film.width() * film.height()));
}

double rms_difference(const Film& a, const Film& b) {
  double sum = 0.0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = a.pixel_stats(x, y).mean[c] - b.pixel_stats(x, y).mean[c];
        sum += d * d;
      }
  return std::sqrt(sum / (3.0 * a.width() * a.height()));
}

TEST(Stability, CornellBoxIsTheSameImageAtAnyScaleAndOffset) {
  // Same seed, so the same random numbers drive the same paths: with a robust ray offset the
  // images differ only where float rounding sends a path another way. A fixed epsilon would
  // leak light or show acne: renderer 0.4.0's 1/65536 near the origin made the 1e-8 box 27 %
  // darker and the 1e-12 box black. Tolerance: a quarter of the image's own noise, rms, and
  // the means within 4 combined standard errors, from 1e-12 to 1e12 (float's range for
  // tracing: ray_offset.h, scene_range.h).
  const testing::Rendered base = render_job(cornell_job("cornell-box"));
  const double noise = noise_level(base.film);
  for (const char* variant : {"cornell-box-scale-1e-12", "cornell-box-scale-1e-8", "cornell-box-scale-1e-4",
                              "cornell-box-scale-1e4", "cornell-box-scale-1e8", "cornell-box-scale-1e12",
                              "cornell-box-offset-1e5"}) {
    const testing::Rendered other = render_job(cornell_job(variant));
    EXPECT_LT(rms_difference(base.film, other.film), 0.25 * noise) << variant;
    EXPECT_EQ(other.counters.discarded_samples, 0u) << variant;
    for (int c = 0; c < 3; ++c) {
      const testing::ImageMean a = image_mean(base.film, c), b = image_mean(other.film, c);
      EXPECT_NEAR(a.mean, b.mean, kSigmas * std::hypot(a.standard_error, b.standard_error)) << variant;
    }
  }
}

TEST(Stability, BrokenGeometryRendersFiniteAndWarns) {
  const nlohmann::json job = {{"scene", "configs/scenes/broken-geometry.gltf"},
                              {"resolution", {16, 16}},
                              {"spp", 16},
                              {"background", {1, 1, 1}}};
  const testing::Rendered r = render_job(job);
  EXPECT_EQ(r.counters.discarded_samples, 0u);
  const Image image = r.film.to_image(true);
  for (float v : image.data) ASSERT_TRUE(std::isfinite(v));
  EXPECT_FALSE(load_scene("configs/scenes/broken-geometry.gltf").warnings.empty());
}

TEST(Stability, LongPathsInABoxOfAlbedo099StayUnbiased) {
  // Radiance inside a closed box of albedo 0.99 emitting 0.01 is 1: paths average 100
  // bounces. Unbounded depth, ended by roulette alone.
  const nlohmann::json job = {{"scene", "configs/scenes/closed-box-albedo-0.99.gltf"},
                              {"resolution", {4, 4}},
                              {"spp", 1024},
                              {"integrator",
                               {{"max_depth", -1}, {"nee", false}, {"roulette", {{"mode", "albedo"}, {"start_depth", 0}}}}}};
  const testing::Rendered r = render_job(job);
  const testing::ImageMean m = image_mean(r.film, 0);
  EXPECT_NEAR(m.mean, 1.0, kSigmas * m.standard_error);
  EXPECT_GT(double(r.counters.bounce_rays) / double(r.counters.camera_paths), 50.0);
  // Survival 0.99 per bounce: a path outlives the 1024-bounce cap with probability
  // 0.99^1024 = 3.4e-5; those few are counted, and their truncation bias is below 1e-4.
  EXPECT_LE(r.counters.safety_cap_paths, r.counters.camera_paths / 1000);
}

TEST(Stability, MaxDepthTruncationIsCounted) {
  const nlohmann::json job = {{"scene", "configs/scenes/closed-box-albedo-0.99.gltf"},
                              {"resolution", {4, 4}},
                              {"spp", 16},
                              {"integrator", {{"max_depth", 10}, {"nee", false}, {"roulette", {{"mode", "off"}}}}}};
  const testing::Rendered r = render_job(job);
  EXPECT_EQ(r.counters.depth_cut_paths, r.counters.camera_paths);  // a closed box: every path hits the cap
  EXPECT_EQ(r.counters.bounce_rays, 10u * r.counters.camera_paths);
}

TEST(Stability, TenThousandSamplesOfAConstantAreExact) {
  // Cosine-sampled white furnace: every estimate is exactly 0.8f * 0.5f (or the background).
  // Summing 10k copies of a 24-bit value in double is exact, so the pixel is too.
  const nlohmann::json job = {{"scene", "configs/scenes/furnace.gltf"},
                              {"resolution", {8, 8}},
                              {"spp", 10000},
                              {"background", {0.5, 0.5, 0.5}},
                              {"integrator", {{"roulette", {{"mode", "off"}}}}}};
  const Image image = render_job(job).film.to_image(false);
  const float sphere = 0.8f * 0.5f;
  EXPECT_EQ(image.at(4, 4, 0), sphere);
  EXPECT_EQ(image.at(0, 0, 0), 0.5f);
}

}  // namespace
}  // namespace mcrt
