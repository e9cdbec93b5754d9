#pragma once
// The scene's triangles in one Embree BVH, with the per-triangle data shading needs.
// Set up once, committed once; every thread intersects it with its own context.
#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "scene/scene_data.h"

namespace mcrt {

// The three kinds of ray the path tracer casts, each through its own query.
enum class RayKind : uint8_t {
  camera,  // closest hit to infinity, in coherent packets
  bounce,  // closest hit to infinity, one at a time
  shadow,  // occlusion of origin + t * direction, t in (0, 1)
};

// A ray as the renderer cast it, for replaying the same mix through bare Embree (bench).
struct RecordedRay {
  glm::vec3 origin;
  glm::vec3 direction;
  RayKind kind;
};

// What shading needs of one triangle, in one record: a hit costs one cache line on a
// million-triangle scene instead of look-ups in four arrays.
struct TriangleRecord {
  glm::vec3 p0;
  glm::vec3 edge1, edge2;  // p1 - p0 and p2 - p0, in float as the hit point uses them
  glm::vec3 normal;        // unit normal of the front (counter-clockwise) face
  float area;
  uint32_t material;  // index into SceneData::materials
};

// A segment whose interior a shadow ray tests.
struct Segment {
  glm::vec3 from;
  glm::vec3 to;
};

// Camera and shadow rays go to Embree this many at a time (rtcIntersect16, rtcOccluded16).
inline constexpr int kPacketSize = 16;

// A ray from `origin` along `direction` to infinity with no hit yet, for rtcIntersect1.
RTCRayHit make_ray_hit(const glm::vec3& origin, const glm::vec3& direction);
// Lane `lane` of a packet: origin + t * direction, t in (0, tfar).
void set_lane(RTCRay16& packet, int lane, const glm::vec3& origin, const glm::vec3& direction, float tfar);

struct SurfaceHit {
  uint32_t triangle;
  float distance;
  glm::vec3 point;  // interpolated from the triangle's vertices, not origin + t * direction
  glm::vec3 error;  // per coordinate, how far `point` may lie off the triangle's plane (ray_offset.h)
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const SceneData& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Closest hit along origin + t * direction, t in (0, inf); false when the ray leaves.
  bool intersect(const glm::vec3& origin, const glm::vec3& direction, SurfaceHit& hit) const;
  // Closest hits of the rays origins[i] + t * directions[i], i < count <= kPacketSize, traced
  // as one packet (rtcIntersect16); `coherent` tells Embree they start and head alike, as
  // camera rays through neighbouring samples do. hits[i] is set where found[i].
  void intersect(const glm::vec3* origins, const glm::vec3* directions, int count, bool coherent,
                 SurfaceHit* hits, bool* found) const;
  // For segments[0..count), count <= kPacketSize, whether anything lies strictly between
  // `from` and `to` (short of `to` by kShadowEpsilon of the segment, ray_offset.h): one rtcOccluded16 call, several times the throughput of rtcOccluded1.
  void occluded(const Segment* segments, int count, bool* occluded) const;

  const TriangleRecord& triangle(uint32_t triangle) const { return triangles_[triangle]; }
  double build_seconds() const { return build_seconds_; }

  // Appends every ray cast from now on to `log` (nullptr stops). Single-threaded use only.
  void record_rays(std::vector<RecordedRay>* log) { ray_log_ = log; }
  // The committed Embree scene, for the bench's bare replay of recorded rays.
  RTCScene handle() const { return scene_; }

 private:
  // The hit at barycentrics (u, v) of `triangle`, its point interpolated from the vertices.
  SurfaceHit surface_hit(uint32_t triangle, float distance, float u, float v) const;

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<TriangleRecord> triangles_;
  std::vector<RecordedRay>* ray_log_ = nullptr;
  double build_seconds_ = 0.0;
};

}  // namespace mcrt
