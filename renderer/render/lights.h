#pragma once
// Area lights: every emissive triangle, chosen with probability proportional to its power, then
// a point on it sampled uniformly by area or, with LightSampling::solid_angle, a direction
// uniformly over the solid angle it subtends. Emission is one-sided (front face) unless the
// material is double-sided.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/embree_scene.h"
#include "render/job.h"
#include "scene/scene_data.h"

namespace mcrt {

struct LightSample {
  glm::vec3 point;
  glm::vec3 point_error;  // how far `point` may lie off the light's plane (ray_offset.h)
  glm::vec3 direction;   // unit, from the shading point to `point`
  glm::vec3 normal;      // the emitting side's normal, facing the shading point
  glm::vec3 radiance;
  float pdf_solid_angle;  // of choosing this point, seen from the shading point
};

class Lights {
 public:
  Lights(const SceneData& scene, const EmbreeScene& geometry, LightSampling sampling = LightSampling::area);

  // What the renderer cannot represent about these lights in float (a light too small for its
  // coordinates, a pdf that overflows), each kind once with its count: for the result line.
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Whether there is anything to sample (emitters of zero total power are only hit, never sampled).
  bool empty() const { return cdf_.empty(); }

  // A point on a light for shading point `p`, into `out`; false when the chosen light faces
  // away. (An out-parameter, not std::optional: returning the 56-byte record through the stack
  // cost a store-forwarding stall per shadow ray.) One 2D
  // sample does both: u.x picks the light by power and is then rescaled within that light's
  // interval of the CDF to pick the point, so stratification of u carries over to the point
  // and direct lighting is a 2D problem per vertex (pixel 2D + light 2D = the chapter's 4D).
  // By solid angle, the rescaled u picks a direction instead (Arvo 1995), which removes the
  // 1/r^2 and cosine variation of area sampling near a light.
  bool sample(const glm::vec3& p, glm::dvec2 u, LightSample& out) const;

  // Radiance leaving triangle `triangle` toward direction `toward` (unit, pointing away from it).
  glm::vec3 emitted(uint32_t triangle, const glm::vec3& toward) const;

  // The solid-angle pdf that sample() would have produced this hit from `from`: for MIS.
  float pdf_solid_angle(uint32_t triangle, const glm::vec3& from, const glm::vec3& point) const;

 private:
  // One emissive triangle with everything sampling and MIS need of it, copied out of the
  // scene so that a light sample touches this record only.
  struct Light {
    glm::vec3 p0, edge1, edge2;
    glm::vec3 normal;
    glm::vec3 radiance;
    float choice;    // probability of choosing this light
    float area_pdf;  // choice / area: the pdf per unit area
    bool double_sided;
    double cdf_low;          // where this light's interval of the CDF starts
    double inverse_width;    // 1 / the interval's width: rescales u.x into it without a division
  };
  static constexpr uint32_t kNotALight = ~0u;
  // The light seen from a shading point: its vertices' directions and the solid angle they span.
  struct SphericalTriangle {
    glm::vec3 a, b, c;
    float area;  // 0: sample by area here
  };
  // `light` as seen from `p`, with area 0 unless solid-angle sampling applies there.
  SphericalTriangle spherical_triangle(const Light& light, const glm::vec3& p) const;
  // Solid-angle pdf of a point at squared distance `distance_squared` seen at cosine `cos_light`,
  // for the strategy that sampled it: by area, or by a solid angle `spherical_area` > 0.
  static float solid_angle_pdf(const Light& light, float distance_squared, float cos_light, float spherical_area) {
    if (spherical_area > 0.0f) return light.choice / spherical_area;
    return light.area_pdf * distance_squared / cos_light;
  }
  // Adds to warnings_ the lights whose size or pdf float cannot represent.
  void check_float_range(const SceneData& scene);

  LightSampling sampling_;
  std::vector<std::string> warnings_;

  std::vector<Light> lights_;                // every emissive triangle
  std::vector<double> cdf_;                  // cumulative power over lights_, cdf_.back() == 1; empty if no power
  std::vector<uint32_t> light_of_triangle_;  // index into lights_ per scene triangle, or kNotALight
};

}  // namespace mcrt
