#pragma once
// The bench's bound: the renderer's recorded rays through bare Embree, each kind with its best
// query in a tight loop over rays laid out for it in advance, so that "fraction of bare Embree"
// compares the renderer with what this Embree can do on the same rays and nothing else.
#include <cstddef>
#include <vector>

#include <embree3/rtcore.h>

#include "render/embree_scene.h"

namespace mcrt {

// Rays per second of each kind through each query measured.
struct KindRates {
  double camera_x16 = 0.0;  // rtcIntersect16, coherent
  double bounce_x1 = 0.0;   // rtcIntersect1
  double bounce_x16 = 0.0;  // rtcIntersect16, incoherent
  double shadow_x1 = 0.0;   // rtcOccluded1
  double shadow_x16 = 0.0;  // rtcOccluded16
  double bounce_best() const { return bounce_x1 > bounce_x16 ? bounce_x1 : bounce_x16; }
  double shadow_best() const { return shadow_x1 > shadow_x16 ? shadow_x1 : shadow_x16; }
};

// Per kind, the recorded rays' counts.
struct RayMix {
  size_t camera = 0, bounce = 0, shadow = 0;
};

// Camera paths per second if tracing these rays, each kind at its best measured rate, were all a
// renderer did: 1 / (sum over kinds of rays per path / rays per second).
double bound_paths_per_second(const KindRates& rates, const RayMix& mix, size_t camera_paths);

class EmbreeBound {
 public:
  // Lays the rays out as each query wants them (untimed): 16-wide packets in recorded order
  // for the packet queries, single rays for rtcIntersect1 and rtcOccluded1.
  EmbreeBound(RTCScene scene, const std::vector<RecordedRay>& rays);

  // Each kind's rate on `threads` threads, each thread with FTZ/DAZ set and its share of the
  // rays; every rate from at least `min_seconds` of tracing, resetting the rays between passes
  // (untimed, as Embree overwrites them).
  KindRates measure(unsigned threads, double min_seconds) const;
  const RayMix& mix() const { return mix_; }

 private:
  RTCScene scene_;
  RayMix mix_;
  std::vector<RTCRayHit16> camera_packets_, bounce_packets_;
  std::vector<RTCRay16> shadow_packets_;
  std::vector<RTCRayHit> bounce_rays_;
  std::vector<RTCRay> shadow_rays_;
};

}  // namespace mcrt
