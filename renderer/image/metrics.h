#pragma once
// Error of a rendered image against a reference, as docs/job.md defines it: over all pixels and
// the colour channels R, G, B (found by name; other channels are ignored), with d = A - R,
//   RMSE = sqrt(mean(d^2)),  relative MSE = mean(d^2 / (R^2 + 0.01)),  MAE = mean(|d|),
//   mean error = mean(d): the signed bias of the image's overall level (zero in expectation for
//   an unbiased estimator, which is what Russian roulette studies check).
// The 0.01 keeps the relative error finite where the reference is black.
// Two more RMSEs measure what whole-image HDR RMSE hides behind a light the camera sees:
//   display RMSE: of sRGB(clamp(A, 0, 1)) against sRGB(clamp(R, 0, 1)), what a viewer sees;
//   masked RMSE: over the pixels whose reference sees no emitter (emitter mask below), where
//   the error is the estimator's rather than the light's anti-aliased outline.
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "image/image.h"

namespace mcrt {

struct ImageMetrics {
  double rmse = 0.0;
  double rel_mse = 0.0;
  double mae = 0.0;
  double mean_error = 0.0;
  double rmse_display = 0.0;
  // Both unset when the reference has no "emitter_fraction" channel; rmse_masked also when
  // every pixel sees an emitter (rmse_masked_pixels is then 0).
  std::optional<double> rmse_masked;
  std::optional<int64_t> rmse_masked_pixels;  // the pixels rmse_masked is over
};

// The emitter mask: a pixel sees an emitter when the reference's emitter_fraction of it or of
// one of its 8 neighbours is above 0. The neighbours make it robust to the reference's finite
// samples: a pixel that the light's outline only grazes may get no reference sample on the
// light, yet its test samples that do hit it carry the edge's full variance; the outline is a
// connected curve, so such a pixel borders one where the reference found the light.

// Sums run in double in pixel order, so the result is the same on every run. Throws
// mcrt::InputError naming "test image" or "reference image" for a missing R/G/B channel or a
// NaN/Inf sample, and "image size" when the sizes differ.
ImageMetrics compare_images(const Image& test, const Image& reference);

// {"rmse", "rel_mse", "mae", "mean_error", "rmse_display", "rmse_masked",
//  "rmse_masked_pixels"}; the last two null when unset.
nlohmann::json to_json(const ImageMetrics& metrics);

}  // namespace mcrt
