#include "render/bsdf.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "render/sampling_math.h"

namespace mcrt {
namespace {

glm::vec3 reflect(const glm::vec3& wo, const glm::vec3& n) { return 2.0f * glm::dot(wo, n) * n - wo; }

bool sample_lambert(const Material& material, const glm::vec3& n, glm::dvec2 u, Hemisphere hemisphere,
                    BsdfSample& out) {
  const Frame frame(n);
  const float u1 = unit_float(u.x), u2 = unit_float(u.y);
  const glm::vec3 local =
      hemisphere == Hemisphere::cosine ? sample_cosine_hemisphere(u1, u2) : sample_uniform_hemisphere(u1, u2);
  if (local.z <= 0.0f) return false;
  const float pdf = lambert_pdf(local.z, hemisphere);
  // Eq. 15.2: f cos / p; with cosine sampling the cosine and pi cancel exactly.
  const glm::vec3 weight = hemisphere == Hemisphere::cosine ? material.base_color : lambert_f(material) * local.z / pdf;
  out = BsdfSample{glm::normalize(frame.to_world(local)), weight, pdf, false};
  return true;
}

// Exact Fresnel reflectance of a smooth dielectric for unpolarized light. `eta` = eta_t / eta_i.
float fresnel_dielectric(float cos_i, float eta, float& cos_t) {
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;  // total internal reflection
  cos_t = std::sqrt(1.0f - sin2_t);
  const float parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (parallel * parallel + perpendicular * perpendicular);
}

bool sample_dielectric(const Material& material, const glm::vec3& n, const glm::vec3& wo, glm::dvec2 u,
                       BsdfSample& out) {
  const float cos_o = glm::dot(wo, n);
  const bool entering = cos_o > 0.0f;  // the front face is the outside
  const glm::vec3 facing = entering ? n : -n;
  const float eta = entering ? material.ior : 1.0f / material.ior;
  const float cos_i = std::abs(cos_o);
  float cos_t = 0.0f;
  const float reflectance = fresnel_dielectric(cos_i, eta, cos_t);
  // Choose reflection with probability F: the Fresnel factors cancel against the pdf.
  if (u.x < reflectance) {
    out = BsdfSample{reflect(wo, facing), glm::vec3(1.0f), 1.0f, true};
    return true;
  }
  const glm::vec3 refracted = glm::normalize(-wo / eta + (cos_i / eta - cos_t) * facing);
  // Radiance is compressed by (eta_t / eta_i)^2 crossing into the denser medium (Veach 1997, 5.2).
  out = BsdfSample{refracted, glm::vec3(1.0f / (eta * eta)), 1.0f, true};
  return true;
}

}  // namespace

bool sample_bsdf(const Material& material, const glm::vec3& normal, const glm::vec3& wo, glm::dvec2 u,
                 Hemisphere hemisphere, BsdfSample& out) {
  // Opaque surfaces reflect on whichever side is seen.
  const glm::vec3 facing = glm::dot(wo, normal) >= 0.0f ? normal : -normal;
  switch (material.kind) {
    case MaterialKind::lambertian: return sample_lambert(material, facing, u, hemisphere, out);
    case MaterialKind::mirror: out = BsdfSample{reflect(wo, facing), material.base_color, 1.0f, true}; return true;
    case MaterialKind::dielectric: return sample_dielectric(material, normal, wo, u, out);
  }
  return false;
}

}  // namespace mcrt
