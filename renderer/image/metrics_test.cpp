#include "image/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "util/input_error.h"

namespace mcrt {
namespace {

// A 2x1 image from per-pixel (R, G, B), stored with channels in `names` order.
Image two_pixels(const float rgb[2][3], std::vector<std::string> names) {
  Image image{2, 1, std::move(names), {}};
  image.data.assign(2 * image.channels(), 7.0f);  // 7 in any channel that is not R, G or B
  const char* colour[3] = {"R", "G", "B"};
  for (int x = 0; x < 2; ++x) {
    for (int i = 0; i < 3; ++i) image.at(x, 0, image.channel_index(colour[i])) = rgb[x][i];
  }
  return image;
}

// The InputError that comparing `test` with `reference` throws, or nothing if it throws none.
std::optional<InputError> input_error_of(const Image& test, const Image& reference) {
  try {
    compare_images(test, reference);
  } catch (const InputError& error) {
    return error;
  }
  return std::nullopt;
}

const float kReference[2][3] = {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}};
const float kTest[2][3] = {{0.1f, 0.0f, 0.0f}, {1.0f, 0.5f, 1.3f}};

TEST(CompareImages, MatchesHandComputedValues) {
  // Differences 0.1, 0, 0 | 0, -0.5, 0.3 over 6 samples:
  //   RMSE = sqrt((0.01 + 0.25 + 0.09) / 6);
  //   rel MSE = (0.01 / 0.01 + 0.25 / 1.01 + 0.09 / 1.01) / 6 (reference 0 and 1);
  //   MAE = (0.1 + 0.5 + 0.3) / 6; mean error = (0.1 - 0.5 + 0.3) / 6.
  // The test image keeps its channels in another order, with an AOV first, and the reference
  // has an alpha: both must be ignored since channels are matched by name.
  const Image test = two_pixels(kTest, {"spp", "B", "G", "R"});
  const Image reference = two_pixels(kReference, {"R", "G", "B", "A"});
  const ImageMetrics metrics = compare_images(test, reference);
  EXPECT_NEAR(metrics.rmse, std::sqrt(0.35 / 6.0), 1e-7);
  EXPECT_NEAR(metrics.rel_mse, (1.0 + 0.34 / 1.01) / 6.0, 1e-7);
  EXPECT_NEAR(metrics.mae, 0.9 / 6.0, 1e-7);
  EXPECT_NEAR(metrics.mean_error, -0.1 / 6.0, 1e-7);
}

TEST(CompareImages, IsNotSymmetricBecauseRelativeErrorDividesByTheReference) {
  const Image a = two_pixels(kTest, {"R", "G", "B"});
  const Image b = two_pixels(kReference, {"R", "G", "B"});
  const ImageMetrics forward = compare_images(a, b);
  const ImageMetrics backward = compare_images(b, a);
  EXPECT_DOUBLE_EQ(forward.rmse, backward.rmse);
  EXPECT_DOUBLE_EQ(forward.mae, backward.mae);
  // Backwards the "reference" is kTest: 0.01 / (0.1^2 + 0.01) + 0.25 / (0.5^2 + 0.01) +
  // 0.09 / (1.3^2 + 0.01), over 6 samples.
  EXPECT_NEAR(backward.rel_mse, (0.01 / 0.02 + 0.25 / 0.26 + 0.09 / 1.70) / 6.0, 1e-7);
  EXPECT_NEAR(forward.rel_mse, (1.0 + 0.34 / 1.01) / 6.0, 1e-7);
}

TEST(CompareImages, IdenticalImagesHaveNoError) {
  const Image image = two_pixels(kTest, {"R", "G", "B"});
  const ImageMetrics metrics = compare_images(image, image);
  EXPECT_EQ(metrics.rmse, 0.0);
  EXPECT_EQ(metrics.rel_mse, 0.0);
  EXPECT_EQ(metrics.mae, 0.0);
}

TEST(CompareImages, SizeMismatchNamesBothSizes) {
  const Image test = two_pixels(kTest, {"R", "G", "B"});
  Image reference{1, 2, {"R", "G", "B"}, std::vector<float>(6, 0.0f)};
  const auto error = input_error_of(test, reference);
  ASSERT_TRUE(error) << "compared images of different sizes";
  EXPECT_EQ(error->where(), "image size");
  EXPECT_NE(std::string(error->what()).find("2x1"), std::string::npos) << error->what();
  EXPECT_NE(std::string(error->what()).find("1x2"), std::string::npos) << error->what();
}

TEST(CompareImages, MissingChannelNamesTheImageAndTheChannel) {
  const Image test = two_pixels(kTest, {"R", "G", "B"});
  const Image no_green{2, 1, {"R", "B"}, std::vector<float>(4, 0.0f)};
  const auto reference_error = input_error_of(test, no_green);
  ASSERT_TRUE(reference_error) << "compared against an image without G";
  EXPECT_EQ(reference_error->where(), "reference image");
  EXPECT_NE(std::string(reference_error->what()).find("channel G"), std::string::npos)
      << reference_error->what();
  const auto test_error = input_error_of(no_green, test);
  ASSERT_TRUE(test_error) << "compared an image without G";
  EXPECT_EQ(test_error->where(), "test image");
}

TEST(CompareImages, NonFiniteSampleIsBadInput) {
  Image test = two_pixels(kTest, {"R", "G", "B"});
  test.at(1, 0, 2) = std::numeric_limits<float>::quiet_NaN();
  const Image reference = two_pixels(kReference, {"R", "G", "B"});
  const auto error = input_error_of(test, reference);
  ASSERT_TRUE(error) << "a NaN made it into the metrics";
  EXPECT_EQ(error->where(), "test image");
  EXPECT_NE(std::string(error->what()).find("pixel (1, 0) channel B"), std::string::npos)
      << error->what();
}

TEST(CompareImages, DisplayRmseComparesClampedSrgbEncodings) {
  // Reference (0.5, 2, 0) | (0.001, 1, 1); test (0.25, 3, -0.1) | (0.001, 1, 1). Encoded and
  // clamped: 2 and 3 both become 1, -0.1 and 0 both 0, so only R of pixel 0 differs:
  // sRGB(0.5) = 0.7353569830524495, sRGB(0.25) = 0.5370987304831942, over 6 samples. The HDR
  // RMSE is dominated by the 2 -> 3 step instead.
  const float reference_rgb[2][3] = {{0.5f, 2.0f, 0.0f}, {0.001f, 1.0f, 1.0f}};
  const float test_rgb[2][3] = {{0.25f, 3.0f, -0.1f}, {0.001f, 1.0f, 1.0f}};
  const ImageMetrics metrics = compare_images(two_pixels(test_rgb, {"R", "G", "B"}),
                                              two_pixels(reference_rgb, {"R", "G", "B"}));
  const double step = 0.7353569830524495 - 0.5370987304831942;
  EXPECT_NEAR(metrics.rmse_display, std::sqrt(step * step / 6.0), 1e-7);
  EXPECT_NEAR(metrics.rmse, std::sqrt((0.0625 + 1.0 + 0.01) / 6.0), 1e-7);
}

// A width x height R, G, B, emitter_fraction image: R = G = B = `value`, fraction 0.
Image flat_image(int width, int height, float value) {
  Image image{width, height, {"R", "G", "B", "emitter_fraction"}, {}};
  image.data.assign(static_cast<size_t>(width) * height * 4, value);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(x, y, 3) = 0.0f;
  return image;
}

TEST(CompareImages, MaskedRmseLeavesOutPixelsNearOnesThatSeeAnEmitter) {
  // 4x3 reference, 0.5 everywhere; pixel (0, 0) saw an emitter in 1 % of its samples, so it and
  // its neighbours (1, 0), (0, 1), (1, 1) are left out: 8 pixels remain. The test image errs
  // by 10 at (1, 1) (an outline pixel, left out), by 0.3 in every channel at (3, 2) and by 0.1
  // at (2, 0): masked RMSE = sqrt((3 * 0.09 + 3 * 0.01) / (3 * 8)).
  Image reference = flat_image(4, 3, 0.5f);
  reference.at(0, 0, 3) = 0.01f;
  Image test = flat_image(4, 3, 0.5f);
  for (int c = 0; c < 3; ++c) {
    test.at(1, 1, c) = 10.5f;
    test.at(3, 2, c) = 0.8f;
    test.at(2, 0, c) = 0.6f;
  }
  const ImageMetrics metrics = compare_images(test, reference);
  ASSERT_TRUE(metrics.rmse_masked_pixels);
  EXPECT_EQ(*metrics.rmse_masked_pixels, 8);
  ASSERT_TRUE(metrics.rmse_masked);
  EXPECT_NEAR(*metrics.rmse_masked, std::sqrt((0.27 + 0.03) / 24.0), 1e-6);
  EXPECT_NEAR(metrics.rmse, std::sqrt((3 * 100.0 + 0.27 + 0.03) / 36.0), 1e-5);
}

TEST(CompareImages, MaskNeedsTheReferencesChannelNotTheTestImages) {
  // Without emitter_fraction in the reference there is no mask, whatever the test image has.
  Image with_mask = flat_image(2, 2, 0.5f);
  Image without_mask{2, 2, {"R", "G", "B"}, std::vector<float>(12, 0.25f)};
  const ImageMetrics unmasked = compare_images(with_mask, without_mask);
  EXPECT_FALSE(unmasked.rmse_masked);
  EXPECT_FALSE(unmasked.rmse_masked_pixels);
  // Every pixel of a 2x2 image neighbours (1, 1): none is left to measure.
  with_mask.at(1, 1, 3) = 1.0f;
  const ImageMetrics all_out = compare_images(without_mask, with_mask);
  EXPECT_FALSE(all_out.rmse_masked);
  ASSERT_TRUE(all_out.rmse_masked_pixels);
  EXPECT_EQ(*all_out.rmse_masked_pixels, 0);
}

TEST(MetricsJson, HasTheNamedNumbersAndNullsForAnAbsentMask) {
  ImageMetrics metrics;
  metrics.rmse = 0.25;
  metrics.rel_mse = 0.5;
  metrics.mae = 0.125;
  metrics.mean_error = -0.0625;
  metrics.rmse_display = 0.0078125;
  EXPECT_EQ(to_json(metrics), nlohmann::json::parse(R"({"rmse": 0.25, "rel_mse": 0.5, "mae": 0.125,
      "mean_error": -0.0625, "rmse_display": 0.0078125, "rmse_masked": null,
      "rmse_masked_pixels": null})"));
  metrics.rmse_masked = 0.375;
  metrics.rmse_masked_pixels = 4000;
  EXPECT_EQ(to_json(metrics)["rmse_masked"], 0.375);
  EXPECT_EQ(to_json(metrics)["rmse_masked_pixels"], 4000);
}

}  // namespace
}  // namespace mcrt
