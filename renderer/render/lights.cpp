#include "render/lights.h"

#include <algorithm>

#include <glm/geometric.hpp>

#include "render/sampling_math.h"

namespace mcrt {

Lights::Lights(const SceneData& scene, const EmbreeScene& geometry)
    : light_of_triangle_(scene.triangles.size(), kNotALight) {
  std::vector<double> power;
  std::vector<float> area;
  for (uint32_t t = 0; t < scene.triangles.size(); ++t) {
    const Material& material = scene.materials[scene.triangle_material[t]];
    if (!material.is_emissive()) continue;
    const TriangleRecord& triangle = geometry.triangle(t);
    light_of_triangle_[t] = static_cast<uint32_t>(lights_.size());
    lights_.push_back({triangle.p0, triangle.edge1, triangle.edge2, triangle.normal, material.emission, 0.0f,
                       material.double_sided, 0.0, 0.0});
    area.push_back(triangle.area);
    // Power of a Lambertian emitter: pi * L * area per emitting side.
    power.push_back(luminance(material.emission) * triangle.area * (material.double_sided ? 2.0 : 1.0) * kPi);
  }
  double total = 0.0;
  for (double p : power) total += p;
  if (!(total > 0.0)) return;  // emitters without power are seen when hit, never sampled
  double running = 0.0;
  for (size_t i = 0; i < lights_.size(); ++i) {
    running += power[i];
    cdf_.push_back(running / total);
    const float choice = static_cast<float>(power[i] / total);
    if (choice > 0.0f) lights_[i].area_pdf = choice / area[i];
  }
  cdf_.back() = 1.0;
  for (size_t i = 0; i < lights_.size(); ++i) {
    lights_[i].cdf_low = i == 0 ? 0.0 : cdf_[i - 1];
    const double width = cdf_[i] - lights_[i].cdf_low;
    // Lights without power are never chosen (upper_bound skips empty intervals).
    lights_[i].inverse_width = width > 0.0 ? 1.0 / width : 0.0;
  }
}

bool Lights::sample(const glm::vec3& p, glm::dvec2 u, LightSample& out) const {
  const size_t index =
      std::min<size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), u.x) - cdf_.begin(), lights_.size() - 1);
  const Light& light = lights_[index];
  // The rescaling stays in double: the light's interval of the CDF may be narrow.
  const glm::vec2 b =
      sample_triangle_barycentrics(unit_float((u.x - light.cdf_low) * light.inverse_width), unit_float(u.y));
  const glm::vec3 point = light.p0 + b.x * light.edge1 + b.y * light.edge2;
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
  out.direction = wi;
  out.normal = normal;
  out.radiance = light.radiance;
  out.pdf_solid_angle = solid_angle_pdf(light, distance_squared, cos_light);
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
  const glm::vec3 d = point - from;
  const float distance_squared = glm::dot(d, d);
  const float cos_light = std::abs(glm::dot(d, light.normal)) / std::sqrt(distance_squared);
  if (!(cos_light > 0.0f)) return 0.0f;
  return solid_angle_pdf(light, distance_squared, cos_light);
}

}  // namespace mcrt
