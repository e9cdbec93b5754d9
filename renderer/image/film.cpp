#include "image/film.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace mcrt {
namespace {

std::string pixel_text(int x, int y) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

Film::Film(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("film size must be at least 1x1, not " + size_text(width, height));
  }
  pixels_.resize(static_cast<size_t>(width) * height);
}

size_t Film::pixel_index(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    throw std::out_of_range("pixel " + pixel_text(x, y) + " is outside the " +
                            size_text(width_, height_) + " film");
  }
  return static_cast<size_t>(y) * width_ + x;
}

void Film::add_sample(int x, int y, const glm::dvec3& radiance, bool sees_emitter) {
  if (!std::isfinite(radiance.x) || !std::isfinite(radiance.y) || !std::isfinite(radiance.z)) {
    throw std::invalid_argument("non-finite radiance sample at pixel " + pixel_text(x, y));
  }
  PixelSums& sums = pixels_[pixel_index(x, y)];
  sums.sum += radiance;
  sums.sum_of_squares += radiance * radiance;
  ++sums.count;
  sums.emitter_count += sees_emitter;
}

PixelStats Film::pixel_stats(int x, int y) const {
  const PixelSums& sums = pixels_[pixel_index(x, y)];
  PixelStats stats;
  stats.samples = sums.count;
  if (sums.count == 0) return stats;
  const double n = static_cast<double>(sums.count);
  stats.mean = sums.sum / n;
  stats.emitter_fraction = static_cast<double>(sums.emitter_count) / n;
  if (sums.count < 2) return stats;
  for (int c = 0; c < 3; ++c) {
    // Unbiased sample variance; rounding can push Q - S^2/n a hair below zero.
    const double sample_variance =
        std::max(0.0, (sums.sum_of_squares[c] - sums.sum[c] * sums.sum[c] / n) / (n - 1.0));
    stats.variance_of_mean[c] = sample_variance / n;
  }
  return stats;
}

Image Film::to_image(bool with_aovs) const {
  Image image;
  image.width = width_;
  image.height = height_;
  image.channel_names = {"R", "G", "B", "emitter_fraction"};
  if (with_aovs) {
    image.channel_names.insert(image.channel_names.end(),
                               {"variance.R", "variance.G", "variance.B", "spp"});
  }
  constexpr int kEmitterChannel = 3, kVarianceChannel = 4, kSppChannel = 7;
  image.data.resize(static_cast<size_t>(width_) * height_ * image.channels());
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const PixelStats stats = pixel_stats(x, y);
      for (int c = 0; c < 3; ++c) {
        image.at(x, y, c) = static_cast<float>(stats.mean[c]);
        if (with_aovs) {
          image.at(x, y, kVarianceChannel + c) = static_cast<float>(stats.variance_of_mean[c]);
        }
      }
      image.at(x, y, kEmitterChannel) = static_cast<float>(stats.emitter_fraction);
      if (with_aovs) image.at(x, y, kSppChannel) = static_cast<float>(stats.samples);
    }
  }
  return image;
}

}  // namespace mcrt
