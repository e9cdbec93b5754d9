#include "render/embree_scene.h"

#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "render/ray_offset.h"

namespace mcrt {
namespace {

void throw_embree_error(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(error) + ")");
}

RTCRay make_ray(const glm::vec3& origin, const glm::vec3& direction, float tfar) {
  RTCRay ray;
  ray.org_x = origin.x;
  ray.org_y = origin.y;
  ray.org_z = origin.z;
  ray.dir_x = direction.x;
  ray.dir_y = direction.y;
  ray.dir_z = direction.z;
  ray.tnear = 0.0f;
  ray.tfar = tfar;
  ray.mask = 0xffffffffu;
  ray.flags = 0;
  ray.time = 0.0f;
  return ray;
}

}  // namespace

RTCRayHit make_ray_hit(const glm::vec3& origin, const glm::vec3& direction) {
  RTCRayHit ray_hit;
  ray_hit.ray = make_ray(origin, direction, std::numeric_limits<float>::infinity());
  ray_hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  ray_hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return ray_hit;
}

void set_lane(RTCRay16& packet, int lane, const glm::vec3& origin, const glm::vec3& direction, float tfar) {
  packet.org_x[lane] = origin.x;
  packet.org_y[lane] = origin.y;
  packet.org_z[lane] = origin.z;
  packet.dir_x[lane] = direction.x;
  packet.dir_y[lane] = direction.y;
  packet.dir_z[lane] = direction.z;
  packet.tnear[lane] = 0.0f;
  packet.tfar[lane] = tfar;
  packet.mask[lane] = 0xffffffffu;
  packet.flags[lane] = 0;
  packet.time[lane] = 0.0f;
  packet.id[lane] = unsigned(lane);
}

EmbreeScene::EmbreeScene(const SceneData& scene) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<glm::vec3>& positions = scene.positions;
  triangles_.reserve(scene.triangles.size());
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const glm::uvec3& t = scene.triangles[i];
    const glm::vec3& p0 = positions[t[0]];
    // Normal and area in double: thin triangles far from the origin lose their normal in float.
    const glm::dvec3 cross = glm::cross(glm::dvec3(positions[t[1]]) - glm::dvec3(p0),
                                        glm::dvec3(positions[t[2]]) - glm::dvec3(p0));
    const double length = glm::length(cross);
    triangles_.push_back({p0, positions[t[1]] - p0, positions[t[2]] - p0, glm::vec3(cross / length),
                          static_cast<float>(0.5 * length), scene.triangle_material[i]});
  }

  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
  scene_ = rtcNewScene(device_);
  // No RTC_SCENE_FLAG_ROBUST (Mitsuba 3 sets none either): on ten scenes, hard cases included,
  // it moved the mean image by at most 2 ppm and cost up to 1.2x in paths/s (docs/performance.md).
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), positions.size()));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                                 RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                                                                 scene.triangles.size()));
  if (!vertices || !indices) throw_embree_error(device_, "buffer allocation");
  for (size_t i = 0; i < positions.size(); ++i)
    for (int c = 0; c < 3; ++c) vertices[3 * i + c] = positions[i][c];
  for (size_t i = 0; i < scene.triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) indices[3 * i + c] = scene.triangles[i][c];
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw_embree_error(device_, "scene build");
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

EmbreeScene::~EmbreeScene() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

bool EmbreeScene::intersect(const glm::vec3& origin, const glm::vec3& direction, SurfaceHit& hit) const {
  if (ray_log_) ray_log_->push_back({origin, direction, RayKind::bounce});
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit ray_hit = make_ray_hit(origin, direction);
  rtcIntersect1(scene_, &context, &ray_hit);
  if (ray_hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit = surface_hit(ray_hit.hit.primID, ray_hit.ray.tfar, ray_hit.hit.u, ray_hit.hit.v);
  return true;
}

void EmbreeScene::intersect(const glm::vec3* origins, const glm::vec3* directions, int count, bool coherent,
                            SurfaceHit* hits, bool* found) const {
  alignas(64) int valid[kPacketSize];
  alignas(64) RTCRayHit16 packet;
  for (int i = 0; i < kPacketSize; ++i) {
    // Unused lanes repeat lane 0 so that they hold finite numbers; `valid` switches them off.
    const int lane = i < count ? i : 0;
    if (i < count && ray_log_) ray_log_->push_back({origins[i], directions[i], RayKind::camera});
    valid[i] = i < count ? -1 : 0;
    set_lane(packet.ray, i, origins[lane], directions[lane], std::numeric_limits<float>::infinity());
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcIntersect16(valid, scene_, &context, &packet);
  for (int i = 0; i < count; ++i) {
    found[i] = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    if (found[i]) hits[i] = surface_hit(packet.hit.primID[i], packet.ray.tfar[i], packet.hit.u[i], packet.hit.v[i]);
  }
}

SurfaceHit EmbreeScene::surface_hit(uint32_t triangle, float distance, float u, float v) const {
  const TriangleRecord& t = triangles_[triangle];
  return SurfaceHit{triangle, distance, t.p0 + u * t.edge1 + v * t.edge2,
                    interpolation_error(t.p0, t.edge1, t.edge2, u, v)};
}

void EmbreeScene::occluded(const Segment* segments, int count, bool* occluded) const {
  alignas(64) int valid[kPacketSize];
  alignas(64) RTCRay16 rays;
  for (int i = 0; i < kPacketSize; ++i) {
    // Unused lanes repeat lane 0 so that they hold finite numbers; `valid` switches them off.
    const Segment& s = segments[i < count ? i : 0];
    if (i < count && ray_log_) ray_log_->push_back({s.from, s.to - s.from, RayKind::shadow});
    valid[i] = i < count ? -1 : 0;
    // Unnormalized direction: t = 1 is `to`, and the segment stops short of it (ray_offset.h).
    set_lane(rays, i, s.from, s.to - s.from, 1.0f - kShadowEpsilon);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded16(valid, scene_, &context, &rays);
  for (int i = 0; i < count; ++i) occluded[i] = rays.tfar[i] < 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace mcrt
