#include "cmd/embree_bound.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <thread>
#include <type_traits>

#include <pmmintrin.h>
#include <xmmintrin.h>

namespace mcrt {
namespace {

// Appends `ray` as the next lane of the last packet of `packets`, starting a packet when full.
// Unused lanes of the last packet repeat lane 0 (finite numbers); the valid mask skips them.
template <typename Packet>
void append_lane(std::vector<Packet>& packets, size_t& count, const RecordedRay& ray, float tfar) {
  const int lane = int(count % kPacketSize);
  if (lane == 0) packets.emplace_back();
  RTCRay16& rays = [&]() -> RTCRay16& {
    if constexpr (std::is_same_v<Packet, RTCRayHit16>) return packets.back().ray;
    else return packets.back();
  }();
  for (int i = lane; i < kPacketSize; ++i) set_lane(rays, i, ray.origin, ray.direction, tfar);
  if constexpr (std::is_same_v<Packet, RTCRayHit16>)
    for (int i = lane; i < kPacketSize; ++i) {
      packets.back().hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packets.back().hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
  ++count;
}

// Rays per second of `trace(work, first, last)` over `pristine` on `threads` threads, each
// with an equal slice: every thread traces its slice in place, again and again from a pristine
// copy (the copy untimed), until it has traced for `min_seconds`; the threads' rates add up.
// `rays_in(first, last)` counts the rays in items [first, last).
template <typename Item, typename Trace, typename RaysIn>
double rays_per_second(const std::vector<Item>& pristine, unsigned threads, double min_seconds, Trace&& trace,
                       RaysIn&& rays_in) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> rates(threads, 0.0);
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        // As Embree asks (and the reference tight loop does): denormals flushed to zero.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        const size_t first = pristine.size() * t / threads, last = pristine.size() * (t + 1) / threads;
        if (first == last) return;
        std::vector<Item> work(last - first);
        double traced = 0.0;
        size_t passes = 0;
        while (traced < min_seconds) {
          std::memcpy(static_cast<void*>(work.data()), &pristine[first], work.size() * sizeof(Item));
          const Clock::time_point start = Clock::now();
          trace(work.data(), first, last);
          traced += std::chrono::duration<double>(Clock::now() - start).count();
          ++passes;
        }
        rates[t] = double(rays_in(first, last)) * passes / traced;
      });
  }
  double total = 0.0;
  for (double rate : rates) total += rate;
  return total;
}

}  // namespace

double bound_paths_per_second(const KindRates& rates, const RayMix& mix, size_t camera_paths) {
  const double seconds = mix.camera / rates.camera_x16 + mix.bounce / rates.bounce_best() +
                         mix.shadow / rates.shadow_best();
  return camera_paths / seconds;
}

EmbreeBound::EmbreeBound(RTCScene scene, const std::vector<RecordedRay>& rays) : scene_(scene) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  for (const RecordedRay& ray : rays) {
    switch (ray.kind) {
      case RayKind::camera: append_lane(camera_packets_, mix_.camera, ray, kInfinity); break;
      case RayKind::bounce:
        append_lane(bounce_packets_, mix_.bounce, ray, kInfinity);
        bounce_rays_.push_back(make_ray_hit(ray.origin, ray.direction));
        break;
      case RayKind::shadow:
        append_lane(shadow_packets_, mix_.shadow, ray, 1.0f);
        shadow_rays_.push_back(make_ray_hit(ray.origin, ray.direction).ray);
        shadow_rays_.back().tfar = 1.0f;
        break;
    }
  }
}

KindRates EmbreeBound::measure(unsigned threads, double min_seconds) const {
  // Packet queries: every lane valid but the unused tail of a kind's last packet.
  auto packet_trace = [&](size_t rays, auto query, RTCIntersectContextFlags flags) {
    return [=, this](auto* work, size_t first, size_t last) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = flags;
      alignas(64) int full[kPacketSize], tail[kPacketSize];
      for (int lane = 0; lane < kPacketSize; ++lane) {
        full[lane] = -1;
        tail[lane] = (rays - 1) / kPacketSize * kPacketSize + lane < rays ? -1 : 0;
      }
      for (size_t i = first; i < last; ++i)
        query((i + 1) * kPacketSize > rays ? tail : full, scene_, &context, &work[i - first]);
    };
  };
  auto packet_rays = [](size_t rays) {
    return [=](size_t first, size_t last) { return std::min(last * kPacketSize, rays) - first * kPacketSize; };
  };
  KindRates rates;
  rates.camera_x16 = rays_per_second(camera_packets_, threads, min_seconds,
                                     packet_trace(mix_.camera, rtcIntersect16, RTC_INTERSECT_CONTEXT_FLAG_COHERENT),
                                     packet_rays(mix_.camera));
  rates.bounce_x16 = rays_per_second(bounce_packets_, threads, min_seconds,
                                     packet_trace(mix_.bounce, rtcIntersect16, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT),
                                     packet_rays(mix_.bounce));
  rates.shadow_x16 = rays_per_second(shadow_packets_, threads, min_seconds,
                                     packet_trace(mix_.shadow, rtcOccluded16, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT),
                                     packet_rays(mix_.shadow));
  // Single-ray queries, incoherent: one call per ray.
  auto single_trace = [&](auto query) {
    return [=, this](auto* work, size_t first, size_t last) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
      for (size_t i = 0; i < last - first; ++i) query(scene_, &context, &work[i]);
    };
  };
  auto single_rays = [](size_t first, size_t last) { return last - first; };
  rates.bounce_x1 = rays_per_second(bounce_rays_, threads, min_seconds, single_trace(rtcIntersect1), single_rays);
  rates.shadow_x1 = rays_per_second(shadow_rays_, threads, min_seconds, single_trace(rtcOccluded1), single_rays);
  return rates;
}

}  // namespace mcrt
