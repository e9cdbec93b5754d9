#include "image/film.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "util/rng.h"

namespace mcrt {
namespace {

// Sample `index` of pixel (x, y): uniform in [0, 1)^3 from a PCG32 stream of its own, so any
// thread can produce any pixel's samples in index order.
glm::dvec3 uniform_sample(int x, int y, int index, int width) {
  Pcg32 rng(0x5eed, static_cast<uint64_t>(y) * width + x);
  glm::dvec3 value(0.0);
  for (int i = 0; i <= index; ++i) {
    value = {rng.next_double(), rng.next_double(), rng.next_double()};
  }
  return value;
}

TEST(Film, MeanAndVarianceOfKnownSamples) {
  // R: 1, 2, 3, 4 -> mean 2.5, s^2 = (30 - 100/4) / 3 = 5/3, variance of mean 5/12.
  // G: 5 four times -> mean 5, variance exactly 0 (Q - S^2/n = 100 - 400/4).
  // B: 0, 0, 0, 8 -> mean 2, s^2 = (64 - 64/4) / 3 = 16, variance of mean 4.
  Film film(3, 2);
  const double red[4] = {1, 2, 3, 4};
  for (int i = 0; i < 4; ++i) film.add_sample(2, 1, {red[i], 5.0, i == 3 ? 8.0 : 0.0});
  const PixelStats stats = film.pixel_stats(2, 1);
  EXPECT_EQ(stats.samples, 4);
  EXPECT_DOUBLE_EQ(stats.mean.x, 2.5);
  EXPECT_DOUBLE_EQ(stats.mean.y, 5.0);
  EXPECT_DOUBLE_EQ(stats.mean.z, 2.0);
  EXPECT_DOUBLE_EQ(stats.variance_of_mean.x, 5.0 / 12.0);
  EXPECT_EQ(stats.variance_of_mean.y, 0.0);
  EXPECT_DOUBLE_EQ(stats.variance_of_mean.z, 4.0);
  const PixelStats untouched = film.pixel_stats(0, 0);
  EXPECT_EQ(untouched.samples, 0);
  EXPECT_EQ(untouched.mean, glm::dvec3(0.0));
}

TEST(Film, OneSampleHasAMeanButNoVariance) {
  Film film(1, 1);
  film.add_sample(0, 0, {0.25, 0.5, 4.0});
  const PixelStats stats = film.pixel_stats(0, 0);
  EXPECT_EQ(stats.samples, 1);
  EXPECT_EQ(stats.mean, glm::dvec3(0.25, 0.5, 4.0));
  EXPECT_EQ(stats.variance_of_mean, glm::dvec3(0.0));
}

TEST(Film, VarianceOfTheMeanEstimatesSigmaSquaredOverN) {
  // n uniform [0, 1) samples: the mean estimates 1/2 with standard error sqrt(1/12 / n); the
  // sample variance estimates 1/12 with standard error sqrt((mu4 - sigma^4) / n), where
  // mu4 = 1/80 and sigma^4 = 1/144 for the uniform distribution. Tolerance: 4 standard errors,
  // fixed seed.
  constexpr int n = 20000;
  Film film(1, 1);
  Pcg32 rng(42);
  for (int i = 0; i < n; ++i) {
    film.add_sample(0, 0, {rng.next_double(), rng.next_double(), rng.next_double()});
  }
  const PixelStats stats = film.pixel_stats(0, 0);
  const double mean_error = std::sqrt(1.0 / 12.0 / n);
  const double variance_error = std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(stats.mean[c], 0.5, 4.0 * mean_error) << "channel " << c;
    EXPECT_NEAR(stats.variance_of_mean[c] * n, 1.0 / 12.0, 4.0 * variance_error)
        << "channel " << c;
  }
}

// Feeds every pixel `samples` samples, rows dealt round-robin to `threads` threads.
Image render_rows(int threads, int width, int height, int samples) {
  Film film(width, height);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      for (int y = t; y < height; y += threads) {
        for (int x = 0; x < width; ++x) {
          for (int i = 0; i < samples; ++i) film.add_sample(x, y, uniform_sample(x, y, i, width));
        }
      }
    });
  }
  for (auto& worker : workers) worker.join();
  return film.to_image(true);
}

TEST(Film, ImageIsBitIdenticalAtAnyThreadCount) {
  const Image one = render_rows(1, 8, 6, 5);
  for (int threads : {2, 3}) {
    const Image many = render_rows(threads, 8, 6, 5);
    ASSERT_EQ(many.data.size(), one.data.size());
    for (size_t i = 0; i < one.data.size(); ++i) {
      // As bits, so that even a -0 against a +0 would show.
      ASSERT_EQ(std::memcmp(&many.data[i], &one.data[i], sizeof(float)), 0)
          << "sample " << i << " with " << threads << " threads";
    }
  }
}

TEST(Film, ToImageChannels) {
  Film film(2, 1);
  film.add_sample(1, 0, {1.0, 2.0, 3.0});
  film.add_sample(1, 0, {3.0, 2.0, 1.0});
  const Image plain = film.to_image(false);
  EXPECT_EQ(plain.channel_names, (std::vector<std::string>{"R", "G", "B", "emitter_fraction"}));
  EXPECT_EQ(plain.width, 2);
  EXPECT_EQ(plain.height, 1);
  ASSERT_EQ(plain.data.size(), 8u);
  EXPECT_EQ(plain.at(1, 0, 0), 2.0f);
  EXPECT_EQ(plain.at(0, 0, 0), 0.0f) << "a pixel without samples is black";

  const Image with_aovs = film.to_image(true);
  EXPECT_EQ(with_aovs.channel_names,
            (std::vector<std::string>{"R", "G", "B", "emitter_fraction", "variance.R",
                                      "variance.G", "variance.B", "spp"}));
  // R: 1, 3 -> s^2 = 2, variance of mean 1; G: 2, 2 -> 0; B like R.
  EXPECT_EQ(with_aovs.at(1, 0, with_aovs.channel_index("R")), 2.0f);
  EXPECT_EQ(with_aovs.at(1, 0, with_aovs.channel_index("variance.R")), 1.0f);
  EXPECT_EQ(with_aovs.at(1, 0, with_aovs.channel_index("variance.G")), 0.0f);
  EXPECT_EQ(with_aovs.at(1, 0, with_aovs.channel_index("variance.B")), 1.0f);
  EXPECT_EQ(with_aovs.at(1, 0, with_aovs.channel_index("spp")), 2.0f);
  EXPECT_EQ(with_aovs.at(0, 0, with_aovs.channel_index("spp")), 0.0f);
}

TEST(Film, EmitterFractionIsTheShareOfSamplesThatSawAnEmitter) {
  // Pixel (0, 0): 1 of 4 samples saw an emitter; (1, 0): none.
  Film first(2, 1);
  first.add_sample(0, 0, glm::dvec3(17.0), true);
  for (int i = 0; i < 3; ++i) first.add_sample(0, 0, glm::dvec3(0.2), false);
  first.add_sample(1, 0, glm::dvec3(0.2));
  EXPECT_EQ(first.pixel_stats(0, 0).emitter_fraction, 0.25);
  EXPECT_EQ(first.pixel_stats(1, 0).emitter_fraction, 0.0);
  const Image image = first.to_image(false);
  const int channel = image.channel_index("emitter_fraction");
  ASSERT_GE(channel, 0);
  EXPECT_EQ(image.at(0, 0, channel), 0.25f);
  EXPECT_EQ(image.at(1, 0, channel), 0.0f);
}

TEST(Film, RefusesNonFiniteSamplesAndPixelsOutside) {
  Film film(2, 2);
  EXPECT_THROW(film.add_sample(0, 0, {std::numeric_limits<double>::quiet_NaN(), 0, 0}),
               std::invalid_argument);
  EXPECT_THROW(film.add_sample(0, 0, {0, std::numeric_limits<double>::infinity(), 0}),
               std::invalid_argument);
  EXPECT_EQ(film.pixel_stats(0, 0).samples, 0) << "a refused sample is not counted";
  EXPECT_THROW(film.add_sample(2, 0, glm::dvec3(1.0)), std::out_of_range);
  EXPECT_THROW(film.add_sample(0, -1, glm::dvec3(1.0)), std::out_of_range);
  EXPECT_THROW(film.pixel_stats(0, 2), std::out_of_range);
  EXPECT_THROW(Film(0, 4), std::invalid_argument);
}

}  // namespace
}  // namespace mcrt
