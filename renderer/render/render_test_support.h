#pragma once
// Rendering a job from a JSON literal in tests, with the scene loaded from configs/scenes/.
#include <nlohmann/json.hpp>

#include "image/film.h"
#include "render/job.h"
#include "render/render_counters.h"
#include "render/renderer.h"
#include "scene/float_range.h"
#include "scene/gltf_loader.h"

namespace mcrt::testing {

struct Rendered {
  Film film;
  RenderCounters counters;
};

inline Rendered render_job(const nlohmann::json& job_json, unsigned threads = 2) {
  const Job job = parse_job(job_json);
  SceneData scene = load_scene(job.scene);
  scale_to_unit_extent(scene);  // as the render command traces it
  const Renderer renderer(job, scene);
  RenderCounters counters;
  Film film = renderer.render(threads, counters);
  return {std::move(film), counters};
}

// The mean of channel c over the pixels [x0, x1) x [y0, y1) with its standard error, from the
// film's per-pixel variance of the mean (pixels are independent).
struct ImageMean {
  double mean;
  double standard_error;
};

inline ImageMean region_mean(const Film& film, int c, int x0, int y0, int x1, int y1) {
  double sum = 0.0, variance = 0.0;
  const double n = double(x1 - x0) * (y1 - y0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const PixelStats stats = film.pixel_stats(x, y);
      sum += stats.mean[c];
      variance += stats.variance_of_mean[c];
    }
  return {sum / n, std::sqrt(variance) / n};
}

// The same over the whole image.
inline ImageMean image_mean(const Film& film, int c) { return region_mean(film, c, 0, 0, film.width(), film.height()); }

}  // namespace mcrt::testing
