// Adaptive sampling: the same total budget as the uniform job, spent where the samples so far
// show the highest relative error, in one or more rounds, deterministically.
#include <numeric>

#include <gtest/gtest.h>

#include "render/adaptive.h"
#include "render/render_test_support.h"

namespace mcrt {
namespace {

using testing::image_mean;
using testing::render_job;

const nlohmann::json kCornell = {{"scene", "configs/scenes/cornell-box.gltf"},
                                 {"resolution", {24, 24}},
                                 {"spp", 32},
                                 {"seed", 5},
                                 {"adaptive", {{"pilot_spp", 8}}}};

TEST(AdaptiveSampling, SpendsExactlyTheUniformBudget) {
  const testing::Rendered r = render_job(kCornell);
  const Image image = r.film.to_image(true);
  const int spp = image.channel_index("spp");
  double total = 0.0, fewest = 1e9, most = 0.0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const double n = image.at(x, y, spp);
      total += n;
      fewest = std::min(fewest, n);
      most = std::max(most, n);
      EXPECT_GE(n, 8.0);  // every pixel keeps its pilot samples
    }
  EXPECT_EQ(total, 32.0 * 24 * 24);
  EXPECT_EQ(r.counters.camera_paths, 32u * 24 * 24);
  EXPECT_GT(most, 2.0 * fewest);  // and the rest really is redistributed
}

TEST(AdaptiveSampling, NoisyPixelsAndTheirNeighboursGetMoreSamples) {
  // A row of five pixels of the same mean, only the first noisy (samples alternating 0 and 1).
  // Smoothed over 3x3, the priorities are p/2, p/3, 0, 0, 0; with 100 more the totals would be
  // 140 * (3/5, 2/5, 0, 0, 0) = 84 and 56, so the shortfalls 76 and 48 share the 100.
  Film pilot(5, 1);
  for (int i = 0; i < 8; ++i) {
    pilot.add_sample(0, 0, glm::dvec3(i % 2 ? 0.0 : 1.0));
    for (int x = 1; x < 5; ++x) pilot.add_sample(x, 0, glm::dvec3(0.5));
  }
  EXPECT_EQ(allocate_adaptive_samples(pilot, 100, 0.0), (std::vector<uint32_t>{61u, 39u, 0u, 0u, 0u}));
  // Half of the round spread evenly, 10 each; the other 50 as 76 : 48.
  EXPECT_EQ(allocate_adaptive_samples(pilot, 100, 0.5), (std::vector<uint32_t>{41u, 29u, 10u, 10u, 10u}));
}

TEST(AdaptiveSampling, APixelAlreadyPastItsTargetGetsNoMore) {
  // Two pixels as noisy as each other (samples alternating 0 and 1), one with 8 samples, one
  // with 100: with 20 more the targets are 64 each, so all 20 go to the first.
  Film film(2, 1);
  for (int i = 0; i < 8; ++i) film.add_sample(0, 0, glm::dvec3(i % 2));
  for (int i = 0; i < 100; ++i) film.add_sample(1, 0, glm::dvec3(i % 2));
  EXPECT_EQ(allocate_adaptive_samples(film, 20, 0.0), (std::vector<uint32_t>{20u, 0u}));
}

TEST(AdaptiveSampling, RoundsGrowTheTotalGeometricallyToTheBudget) {
  EXPECT_EQ(adaptive_round_totals(10, 4, 256, 3), (std::vector<uint64_t>{160u, 640u, 2560u}));
  EXPECT_EQ(adaptive_round_totals(10, 4, 256, 1), (std::vector<uint64_t>{2560u}));
  EXPECT_EQ(adaptive_round_totals(10, 4, 5, 4), (std::vector<uint64_t>{42u, 45u, 47u, 50u}));
}

// Three rounds after the pilot, a quarter of each spread evenly.
nlohmann::json rounds_job() {
  nlohmann::json job = kCornell;
  job["adaptive"] = {{"pilot_spp", 8}, {"rounds", 3}, {"uniform_share", 0.25}};
  return job;
}

TEST(AdaptiveSampling, RoundsSpendExactlyTheBudgetAndKeepEveryPixelsEvenShare) {
  const testing::Rendered r = render_job(rounds_job());
  const Image image = r.film.to_image(true);
  const int spp = image.channel_index("spp");
  double total = 0.0, most = 0.0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      total += image.at(x, y, spp);
      most = std::max(most, double(image.at(x, y, spp)));
      // The pilot's 8, then at least the whole part of a quarter of each round's mean: the
      // rounds take the image from 8 to 12.7, 20.2 and 32 spp, so 1 + 1 + 2 more.
      EXPECT_GE(image.at(x, y, spp), 12.0);
    }
  EXPECT_EQ(total, 32.0 * 24 * 24);
  EXPECT_EQ(r.counters.camera_paths, 32u * 24 * 24);
  EXPECT_GT(most, 64.0);
}

// Not exactly unbiased (adaptive.h says why; results/adaptive measures it at 64x64), but at
// this size its bias is far inside the noise of a 24x24 image. And bit-identical at 1, 2 and 3
// threads.
void expect_agrees_with_uniform_and_is_deterministic(const nlohmann::json& adaptive_job) {
  const testing::Rendered adaptive = render_job(adaptive_job, 2);
  nlohmann::json uniform_job = adaptive_job;
  uniform_job.erase("adaptive");
  uniform_job["seed"] = 6;
  const testing::Rendered uniform = render_job(uniform_job, 2);
  for (int c = 0; c < 3; ++c) {
    const testing::ImageMean a = image_mean(adaptive.film, c), u = image_mean(uniform.film, c);
    EXPECT_NEAR(a.mean, u.mean, 4.0 * std::hypot(a.standard_error, u.standard_error)) << "channel " << c;
  }
  const Image two_threads = adaptive.film.to_image(true);
  EXPECT_EQ(render_job(adaptive_job, 1).film.to_image(true).data, two_threads.data);
  EXPECT_EQ(render_job(adaptive_job, 3).film.to_image(true).data, two_threads.data);
}

TEST(AdaptiveSampling, AgreesWithUniformWithinNoiseAndIsDeterministic) {
  expect_agrees_with_uniform_and_is_deterministic(kCornell);
}

TEST(AdaptiveSampling, RoundsAgreeWithUniformWithinNoiseAndAreDeterministic) {
  expect_agrees_with_uniform_and_is_deterministic(rounds_job());
}

}  // namespace
}  // namespace mcrt
