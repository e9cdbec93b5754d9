#pragma once
// The film: per-pixel accumulation of radiance samples into the Monte Carlo estimate of the
// pixel's value (the sample mean, chapter Eq. 15.2) and its error (the variance of that mean).
//
// Each pixel keeps double sums of the samples, of their squares, and a count. From them:
//   mean = S / n;  sample variance s^2 = (Q - S^2 / n) / (n - 1);  variance of the mean = s^2 / n.
// Plain sums rather than Welford's running mean, which costs a division per sample: in double
// the cancellation in Q - S^2 / n only matters when s is below about 1e-8 of the mean, where
// the result is clamped at 0.
//
// Each pixel also counts the samples whose camera ray saw an emitter directly (the emitter mask
// of docs/job.md). The camera's pixel filter is a box over the pixel, every sample of weight 1,
// so the filter-weighted fraction of such samples is that count over n.
//
// Determinism contract: the render loop writes each pixel from one thread only and adds that
// pixel's samples in sample-index order. Pixels share no state, so no locks are needed and the
// sums, hence the image, are bit-identical at any thread count.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "image/image.h"

namespace mcrt {

struct PixelStats {
  glm::dvec3 mean{0.0};              // 0 while the pixel has no sample
  glm::dvec3 variance_of_mean{0.0};  // s^2 / n per channel; 0 while n < 2 (s^2 is undefined)
  int64_t samples = 0;               // n
  double emitter_fraction = 0.0;     // of the n samples, those whose camera ray saw an emitter
};

class Film {
 public:
  // Throws std::invalid_argument unless both sizes are at least 1.
  Film(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }

  // Adds one radiance sample to pixel (x, y), (0, 0) being the top left. Throws
  // std::out_of_range for a pixel outside the film and std::invalid_argument for a NaN/Inf
  // sample: the integrator discards those (and counts them) before they reach the film.
  // `sees_emitter`: the sample's camera ray saw an emitter directly (its first hit emitted
  // toward the camera).
  void add_sample(int x, int y, const glm::dvec3& radiance, bool sees_emitter = false);

  PixelStats pixel_stats(int x, int y) const;

  // Channels R, G, B (the means, as float) and "emitter_fraction"; with_aovs adds
  // "variance.R", "variance.G", "variance.B" (the variance of the mean) and "spp" (the count).
  Image to_image(bool with_aovs) const;

 private:
  struct PixelSums {
    glm::dvec3 sum{0.0};
    glm::dvec3 sum_of_squares{0.0};
    int64_t count = 0;
    int64_t emitter_count = 0;  // samples whose camera ray saw an emitter
  };

  // Index into pixels_ of (x, y); throws std::out_of_range outside the film.
  size_t pixel_index(int x, int y) const;

  int width_;
  int height_;
  std::vector<PixelSums> pixels_;  // row-major, row 0 at the top
};

}  // namespace mcrt
