#include "render/lights.h"

#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>

#include "render/ray_offset.h"
#include "render/sampling_math.h"

namespace mcrt {
namespace {

// Solid-angle sampling only between these solid angles (pbrt-v4's MinSphericalSampleArea and
// MaxSphericalSampleArea), by area outside them. Below 3e-4 sr the arcs of Arvo's construction
// are so short that 1 - cos of them keeps only about three float digits, and a light that small
// is sampled almost as well by area (r^2 and the cosines hardly vary over it). Above 6.22 sr
// (2 pi is the whole hemisphere) the point sits nearly in the light's plane and the
// construction divides by terms that vanish; MIS with BSDF sampling covers such lights well.
constexpr float kMinSphericalArea = 3e-4f;
constexpr float kMaxSphericalArea = 6.22f;

// An emitter whose shortest edge spans fewer float steps than this at its coordinates has its
// area, and so its power, rounded by more than about 1 %.
constexpr float kMinEdgeInFloatSteps = 256.0f;

// A radiance below anything an image shows (1e-9 of a unit): light lost under it is not warned of.
constexpr double kVisibleRadiance = 1e-9;

float largest_coordinate(const glm::vec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

}  // namespace

Lights::Lights(const SceneData& scene, const EmbreeScene& geometry, LightSampling sampling)
    : sampling_(sampling), light_of_triangle_(scene.triangles.size(), kNotALight) {
  std::vector<double> power;
  std::vector<float> area;
  size_t below_float = 0;  // emitters whose area float cannot hold (under its smallest normal)
  for (uint32_t t = 0; t < scene.triangles.size(); ++t) {
    const Material& material = scene.materials[scene.triangle_material[t]];
    if (!material.is_emissive()) continue;
    const TriangleRecord& triangle = geometry.triangle(t);
    below_float += !(triangle.area >= std::numeric_limits<float>::min());
    light_of_triangle_[t] = static_cast<uint32_t>(lights_.size());
    lights_.push_back({triangle.p0, triangle.edge1, triangle.edge2, triangle.normal, material.emission, 0.0f, 0.0f,
                       material.double_sided, 0.0, 0.0});
    area.push_back(triangle.area);
    // Power of a Lambertian emitter: pi * L * area per emitting side.
    power.push_back(luminance(material.emission) * triangle.area * (material.double_sided ? 2.0 : 1.0) * kPi);
  }
  // A light of 1e-25 m has an area of 1e-50, which float rounds to 0 (or a denormal, whose
  // 1/area overflows): it would be sampled never (zero power) or with an infinite pdf. Either
  // way its direct light is lost; said here, before the early return of a scene lit by it alone.
  if (below_float > 0)
    warnings_.push_back(std::to_string(below_float) +
                        " emissive triangles with an area under float's smallest normal number (1.2e-38): "
                        "their direct light is lost");
  double total = 0.0;
  for (double p : power) total += p;
  if (!(total > 0.0)) return;  // emitters without power are seen when hit, never sampled
  double running = 0.0;
  for (size_t i = 0; i < lights_.size(); ++i) {
    running += power[i];
    cdf_.push_back(running / total);
    lights_[i].choice = static_cast<float>(power[i] / total);
    // Infinite for an area under about 1e-38: check_float_range warns of it.
    if (lights_[i].choice > 0.0f) lights_[i].area_pdf = lights_[i].choice / static_cast<float>(area[i]);
  }
  cdf_.back() = 1.0;
  for (size_t i = 0; i < lights_.size(); ++i) {
    lights_[i].cdf_low = i == 0 ? 0.0 : cdf_[i - 1];
    const double width = cdf_[i] - lights_[i].cdf_low;
    // Lights without power are never chosen (upper_bound skips empty intervals).
    lights_[i].inverse_width = width > 0.0 ? 1.0 / width : 0.0;
  }
  check_float_range(scene);
}

void Lights::check_float_range(const SceneData& scene) {
  // The scene's extent over the vertices of its triangles: a vertex of a dropped triangle (an
  // Inf, a 1e300) is no point a shading point can be at.
  glm::dvec3 low(std::numeric_limits<double>::max()), high(-std::numeric_limits<double>::max());
  for (const glm::uvec3& triangle : scene.triangles)
    for (int corner = 0; corner < 3; ++corner) {
      low = glm::min(low, glm::dvec3(scene.positions[triangle[corner]]));
      high = glm::max(high, glm::dvec3(scene.positions[triangle[corner]]));
    }
  // The largest squared distance a shading point can have from a light, in double.
  const glm::dvec3 extent = scene.triangles.empty() ? glm::dvec3(0.0) : high - low;
  const double farthest_squared = glm::dot(extent, extent);
  size_t rounded = 0, overflowing = 0;
  for (const Light& light : lights_) {
    if (!(light.choice > 0.0f)) continue;
    const float shortest = std::sqrt(std::min({glm::dot(light.edge1, light.edge1), glm::dot(light.edge2, light.edge2),
                                               glm::dot(light.edge2 - light.edge1, light.edge2 - light.edge1)}));
    const float coordinate = std::max({largest_coordinate(light.p0), largest_coordinate(light.p0 + light.edge1),
                                       largest_coordinate(light.p0 + light.edge2)});
    rounded += shortest < kMinEdgeInFloatSteps * std::numeric_limits<float>::epsilon() * coordinate;
    // The solid-angle pdf area_pdf * r^2 / cos, with a cosine down to 1e-3, overflows float at
    // the farthest point. What is lost there is the light's share of the estimate, at most
    // L cos A / r^2 < L * choice / FLT_MAX: it shows only for a radiance near float's range (a
    // tiny light of fixed power). A far wall or a stray vertex lit by an ordinary light loses
    // under 1e-37 of it, and renderer 0.4.0's warning that its light was lost was wrong.
    const bool pdf_overflows = !(double(light.area_pdf) * farthest_squared * 1e3 < std::numeric_limits<float>::max());
    const double lost_bound = double(luminance(light.radiance)) * light.choice / std::numeric_limits<float>::max();
    overflowing += pdf_overflows && lost_bound > kVisibleRadiance;
  }
  if (rounded > 0)
    warnings_.push_back(std::to_string(rounded) +
                        " emissive triangles too small for float at their coordinates (an edge under 256 float "
                        "steps): their area and power are rounded by more than 1 %");
  if (overflowing > 0)
    warnings_.push_back(std::to_string(overflowing) +
                        " emissive triangles so small that their light-sampling pdf overflows float: their direct "
                        "light is lost at the far points of the scene");
}

Lights::SphericalTriangle Lights::spherical_triangle(const Light& light, const glm::vec3& p) const {
  if (sampling_ != LightSampling::solid_angle) return {{}, {}, {}, 0.0f};
  const glm::vec3 a = glm::normalize(light.p0 - p);
  const glm::vec3 b = glm::normalize(light.p0 + light.edge1 - p);
  const glm::vec3 c = glm::normalize(light.p0 + light.edge2 - p);
  const float area = spherical_triangle_area(a, b, c);
  // NaN (p on a vertex) fails both comparisons and falls back to area sampling.
  const bool usable = area >= kMinSphericalArea && area <= kMaxSphericalArea;
  return {a, b, c, usable ? area : 0.0f};
}

bool Lights::sample(const glm::vec3& p, glm::dvec2 u, LightSample& out) const {
  const size_t index =
      std::min<size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), u.x) - cdf_.begin(), lights_.size() - 1);
  const Light& light = lights_[index];
  // The rescaling stays in double: the light's interval of the CDF may be narrow.
  const float u1 = unit_float((u.x - light.cdf_low) * light.inverse_width), u2 = unit_float(u.y);
  const SphericalTriangle seen = spherical_triangle(light, p);
  float b1 = 0.0f, b2 = 0.0f;
  if (seen.area > 0.0f) {
    // Where the sampled direction meets the light's triangle (Moller-Trumbore barycentrics),
    // clamped onto it against rounding.
    const glm::vec3 w = sample_spherical_triangle(seen.a, seen.b, seen.c, seen.area, u1, u2);
    const glm::vec3 s1 = glm::cross(w, light.edge2);
    const float divisor = glm::dot(s1, light.edge1);
    if (divisor == 0.0f) return false;
    const glm::vec3 from_p0 = p - light.p0;
    b1 = std::clamp(glm::dot(from_p0, s1) / divisor, 0.0f, 1.0f);
    b2 = std::clamp(glm::dot(w, glm::cross(from_p0, light.edge1)) / divisor, 0.0f, 1.0f);
    if (b1 + b2 > 1.0f) {
      const float sum = b1 + b2;
      b1 /= sum;
      b2 /= sum;
    }
  } else {
    const glm::vec2 b = sample_triangle_barycentrics(u1, u2);
    b1 = b.x;
    b2 = b.y;
  }
  const glm::vec3 point = light.p0 + b1 * light.edge1 + b2 * light.edge2;
  const glm::vec3 to_light = point - p;
  const float distance_squared = glm::dot(to_light, to_light);
  if (!(distance_squared > 0.0f)) return false;
  const glm::vec3 wi = to_light * (1.0f / std::sqrt(distance_squared));  // glm's vec / scalar divides thrice
  glm::vec3 normal = light.normal;
  float cos_light = -glm::dot(wi, normal);
  if (cos_light <= 0.0f) {
    if (!light.double_sided) return false;
    normal = -normal;
    cos_light = -cos_light;
  }
  out.point = point;
  out.point_error = interpolation_error(light.p0, light.edge1, light.edge2, b1, b2);
  out.direction = wi;
  out.normal = normal;
  out.radiance = light.radiance;
  out.pdf_solid_angle = solid_angle_pdf(light, distance_squared, cos_light, seen.area);
  return true;
}

glm::vec3 Lights::emitted(uint32_t triangle, const glm::vec3& toward) const {
  const uint32_t index = light_of_triangle_[triangle];
  if (index == kNotALight) return glm::vec3(0.0f);
  const Light& light = lights_[index];
  if (!light.double_sided && glm::dot(toward, light.normal) <= 0.0f) return glm::vec3(0.0f);
  return light.radiance;
}

float Lights::pdf_solid_angle(uint32_t triangle, const glm::vec3& from, const glm::vec3& point) const {
  const uint32_t index = light_of_triangle_[triangle];
  if (index == kNotALight || !(lights_[index].area_pdf > 0.0f)) return 0.0f;
  const Light& light = lights_[index];
  // The same test sample() made from `from`, so both strategies' pdfs describe one estimator.
  const float spherical_area = spherical_triangle(light, from).area;
  if (spherical_area > 0.0f) return solid_angle_pdf(light, 0.0f, 0.0f, spherical_area);
  const glm::vec3 d = point - from;
  const float distance_squared = glm::dot(d, d);
  const float cos_light = std::abs(glm::dot(d, light.normal)) / std::sqrt(distance_squared);
  if (!(cos_light > 0.0f)) return 0.0f;
  return solid_angle_pdf(light, distance_squared, cos_light, 0.0f);
}

}  // namespace mcrt
