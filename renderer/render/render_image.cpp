#include "render/render_image.h"

#include <cmath>
#include <vector>

#include "render/adaptive.h"
#include "render/dimensions.h"
#include "render/tiles.h"

namespace mcrt {
namespace {

// Camera samples of one tile, traced in runs. Camera rays go to Embree kPacketSize at a time;
// then each path is traced to its end, its shadow rays waiting in the batch for packets of
// their own. When a run is full or the tile ends, the last packets are traced and the complete
// estimates go to the film in the order they were added, so each pixel still gets its samples
// in index order from one thread. An estimate that is NaN or Inf is discarded and counted,
// never accumulated.
class SampleRun {
 public:
  SampleRun(const PathTracer& tracer, const Sampler& sampler, const Camera& camera, Film& film,
            RenderCounters& counters)
      : tracer_(tracer), sampler_(sampler), camera_(camera), film_(film), counters_(counters),
        shadows_(tracer.geometry()) {
    estimates_.reserve(kRunLength);
  }

  // Samples [first, first + count) of pixel (x, y).
  void add(int x, int y, uint32_t first, uint32_t count) {
    for (uint32_t i = first; i < first + count; ++i) {
      const PixelSample sample{uint32_t(x), uint32_t(y), i};
      const Ray ray = camera_.generate_ray(glm::dvec2(x, y) + sampler_.get_2d(sample, kPixelDimension));
      camera_samples_[camera_packet_size_] = sample;
      camera_origins_[camera_packet_size_] = ray.origin;
      camera_directions_[camera_packet_size_] = ray.direction;
      if (++camera_packet_size_ < kPacketSize) continue;
      trace_camera_packet();
      if (estimates_.size() >= kRunLength) finish();
    }
  }

  // Completes the run's estimates and adds them to the film.
  void finish() {
    trace_camera_packet();
    shadows_.trace_pending();
    for (const Estimate& e : estimates_) {
      const glm::dvec3 radiance = e.unshadowed + shadows_.visible_sum(e.shadows_begin, e.shadows_end);
      if (std::isfinite(radiance.x) && std::isfinite(radiance.y) && std::isfinite(radiance.z))
        film_.add_sample(int(e.sample.x), int(e.sample.y), radiance, e.sees_emitter);
      else
        ++counters_.discarded_samples;
    }
    estimates_.clear();
    shadows_.clear();
  }

 private:
  // Long enough that partly filled shadow packets are rare, short enough to stay in cache; a
  // multiple of kPacketSize.
  static constexpr size_t kRunLength = 16 * kPacketSize;
  struct Estimate {
    PixelSample sample;
    glm::dvec3 unshadowed;  // the estimate without its direct-light terms
    uint32_t shadows_begin, shadows_end;
    bool sees_emitter;  // the camera ray's first hit emits toward the camera (the emitter mask)
  };

  // The queued camera rays' first hits in one packet, then their paths, in queue order.
  void trace_camera_packet() {
    const int size = camera_packet_size_;
    camera_packet_size_ = 0;
    if (size == 0) return;
    SurfaceHit hits[kPacketSize];
    bool found[kPacketSize];
    tracer_.geometry().intersect(camera_origins_, camera_directions_, size, true, hits, found);
    for (int i = 0; i < size; ++i) {
      // Filled in place: an Estimate built on the stack and copied in stalled on store forwarding.
      Estimate& e = estimates_.emplace_back();
      e.sample = camera_samples_[i];
      e.shadows_begin = shadows_.size();
      const Ray camera_ray{camera_origins_[i], camera_directions_[i]};
      const SurfaceHit* first_hit = found[i] ? &hits[i] : nullptr;
      e.unshadowed = tracer_.radiance(camera_samples_[i], camera_ray, first_hit, shadows_, counters_);
      e.sees_emitter = tracer_.camera_sees_emitter(camera_ray, first_hit);
      e.shadows_end = shadows_.size();
    }
  }

  const PathTracer& tracer_;
  const Sampler& sampler_;
  const Camera& camera_;
  Film& film_;
  RenderCounters& counters_;
  ShadowBatch shadows_;
  std::vector<Estimate> estimates_;
  PixelSample camera_samples_[kPacketSize];
  glm::vec3 camera_origins_[kPacketSize];
  glm::vec3 camera_directions_[kPacketSize];
  int camera_packet_size_ = 0;
};

// One pass over the image; samples_of(x, y) gives each pixel's [first, count).
template <typename SampleRange>
void render_pass(const PathTracer& tracer, const Sampler& sampler, const Camera& camera, unsigned threads,
                 Film& film, RenderCounters& counters, SampleRange&& samples_of) {
  std::vector<RenderCounters> per_thread(threads);
  for_each_tile(film.width(), film.height(), threads, [&](const Tile& tile, unsigned thread_index) {
    SampleRun run(tracer, sampler, camera, film, per_thread[thread_index]);
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x) {
        const auto [first, count] = samples_of(x, y);
        run.add(x, y, first, count);
      }
    run.finish();
  });
  for (const RenderCounters& c : per_thread) counters += c;
}

}  // namespace

Film render_image(const Job& job, const PathTracer& tracer, const Sampler& sampler, const Camera& camera,
                  unsigned threads, RenderCounters& counters) {
  Film film(int(job.width), int(job.height));
  if (!job.adaptive) {
    render_pass(tracer, sampler, camera, threads, film, counters,
                [&](int, int) { return std::pair<uint32_t, uint32_t>(0, job.spp); });
    return film;
  }
  const AdaptiveSettings& adaptive = *job.adaptive;
  render_pass(tracer, sampler, camera, threads, film, counters,
              [&](int, int) { return std::pair<uint32_t, uint32_t>(0, adaptive.pilot_spp); });
  const uint64_t pixels = uint64_t(job.width) * job.height;
  // Each pixel's samples so far: the next round continues its sample indices from there.
  std::vector<uint32_t> taken(pixels, adaptive.pilot_spp);
  uint64_t taken_total = pixels * adaptive.pilot_spp;
  for (const uint64_t total : adaptive_round_totals(pixels, adaptive.pilot_spp, job.spp, adaptive.rounds)) {
    const std::vector<uint32_t> extra = allocate_adaptive_samples(film, total - taken_total, adaptive.uniform_share);
    render_pass(tracer, sampler, camera, threads, film, counters, [&](int x, int y) {
      const size_t i = size_t(y) * job.width + x;
      return std::pair<uint32_t, uint32_t>(taken[i], extra[i]);
    });
    for (size_t i = 0; i < pixels; ++i) taken[i] += extra[i];
    taken_total = total;
  }
  return film;
}

}  // namespace mcrt
