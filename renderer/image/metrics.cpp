#include "image/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "image/image_checks.h"
#include "image/image_io.h"
#include "util/input_error.h"

namespace mcrt {
namespace {

// Which channel of `image` holds R, G and B; `which` names the image in errors.
std::array<int, 3> rgb_channels(const Image& image, const std::string& which) {
  if (auto defect = image_defect(image)) throw InputError(which, *defect);
  std::array<int, 3> channels{};
  const char* names[3] = {"R", "G", "B"};
  for (int i = 0; i < 3; ++i) {
    channels[i] = image.channel_index(names[i]);
    if (channels[i] < 0) throw InputError(which, std::string("has no channel ") + names[i]);
  }
  return channels;
}

std::string size_text(const Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

// The emitter mask of metrics.h, row-major; empty when `reference` has no emitter_fraction.
std::vector<bool> sees_emitter_mask(const Image& reference) {
  const int fraction = reference.channel_index("emitter_fraction");
  if (fraction < 0) return {};
  const int width = reference.width, height = reference.height;
  std::vector<bool> mask(static_cast<size_t>(width) * height, false);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!(reference.at(x, y, fraction) > 0.0f)) continue;
      for (int ny = std::max(0, y - 1); ny <= std::min(height - 1, y + 1); ++ny) {
        for (int nx = std::max(0, x - 1); nx <= std::min(width - 1, x + 1); ++nx) {
          mask[static_cast<size_t>(ny) * width + nx] = true;
        }
      }
    }
  }
  return mask;
}

}  // namespace

ImageMetrics compare_images(const Image& test, const Image& reference) {
  const std::array<int, 3> test_rgb = rgb_channels(test, "test image");
  const std::array<int, 3> reference_rgb = rgb_channels(reference, "reference image");
  if (test.width != reference.width || test.height != reference.height) {
    throw InputError("image size", "test image is " + size_text(test) + ", reference image is " +
                                       size_text(reference));
  }
  const std::vector<bool> sees_emitter = sees_emitter_mask(reference);
  double squared_sum = 0.0, relative_squared_sum = 0.0, absolute_sum = 0.0, signed_sum = 0.0;
  double display_squared_sum = 0.0, masked_squared_sum = 0.0;
  int64_t masked_pixels = 0;
  for (int y = 0; y < test.height; ++y) {
    for (int x = 0; x < test.width; ++x) {
      double pixel_squared_sum = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double expected = reference.at(x, y, reference_rgb[i]);
        const double value = test.at(x, y, test_rgb[i]);
        const double difference = value - expected;
        pixel_squared_sum += difference * difference;
        relative_squared_sum += difference * difference / (expected * expected + 0.01);
        absolute_sum += std::abs(difference);
        signed_sum += difference;
        const double display_difference = linear_to_srgb(value) - linear_to_srgb(expected);
        display_squared_sum += display_difference * display_difference;
      }
      squared_sum += pixel_squared_sum;
      if (!sees_emitter.empty() && !sees_emitter[static_cast<size_t>(y) * test.width + x]) {
        masked_squared_sum += pixel_squared_sum;
        ++masked_pixels;
      }
    }
  }
  // An empty image has no error; dividing by zero samples would make NaN.
  const double samples = 3.0 * test.width * test.height;
  if (samples == 0.0) return {};
  ImageMetrics metrics;
  metrics.rmse = std::sqrt(squared_sum / samples);
  metrics.rel_mse = relative_squared_sum / samples;
  metrics.mae = absolute_sum / samples;
  metrics.mean_error = signed_sum / samples;
  metrics.rmse_display = std::sqrt(display_squared_sum / samples);
  if (!sees_emitter.empty()) {
    metrics.rmse_masked_pixels = masked_pixels;
    if (masked_pixels > 0) metrics.rmse_masked = std::sqrt(masked_squared_sum / (3.0 * masked_pixels));
  }
  return metrics;
}

nlohmann::json to_json(const ImageMetrics& metrics) {
  auto or_null = [](const auto& value) { return value ? nlohmann::json(*value) : nlohmann::json(); };
  return {{"rmse", metrics.rmse},
          {"rel_mse", metrics.rel_mse},
          {"mae", metrics.mae},
          {"mean_error", metrics.mean_error},
          {"rmse_display", metrics.rmse_display},
          {"rmse_masked", or_null(metrics.rmse_masked)},
          {"rmse_masked_pixels", or_null(metrics.rmse_masked_pixels)}};
}

}  // namespace mcrt
