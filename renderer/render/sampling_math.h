#pragma once
// Warping [0,1)^2 to the shapes the integrator samples, each with its pdf.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace mcrt {

inline constexpr double kPi = 3.14159265358979323846;

// A right-handed orthonormal basis around unit `n` (Duff et al., "Building an Orthonormal
// Basis, Revisited", JCGT 2017): branch-free and exact at the poles.
struct Frame {
  glm::vec3 tangent, bitangent, normal;
  explicit Frame(const glm::vec3& n) : normal(n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    tangent = glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    bitangent = glm::vec3(b, sign + n.y * n.y * a, -n.y);
  }
  glm::vec3 to_world(const glm::vec3& local) const {
    return local.x * tangent + local.y * bitangent + local.z * normal;
  }
};

// A sampler's double in [0, 1) as a float in [0, 1): plain rounding would give 1 for the
// top 2^-25 of the interval, an endpoint the warps below must never see.
inline float unit_float(double u) { return std::min(static_cast<float>(u), 0x1.fffffep-1f); }

// The warps work in float: their outputs are float directions and points, and float sin/cos
// cost a fraction of double ones.
//
// Cosine-weighted hemisphere around +z: Malley's method on Shirley and Chiu's concentric disk,
// which keeps strata of u contiguous (stratification survives the warp). pdf = cos / pi.
inline glm::vec3 sample_cosine_hemisphere(float u1, float u2) {
  constexpr float kQuarterPi = float(kPi / 4.0), kHalfPi = float(kPi / 2.0);
  const float x = 2.0f * u1 - 1.0f, y = 2.0f * u2 - 1.0f;
  float r = 0.0f, phi = 0.0f;
  if (x != 0.0f || y != 0.0f) {
    if (std::abs(x) > std::abs(y)) {
      r = x;
      phi = kQuarterPi * (y / x);
    } else {
      r = y;
      phi = kHalfPi - kQuarterPi * (x / y);
    }
  }
  const float z = std::sqrt(std::max(0.0f, 1.0f - r * r));
  return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// Uniform hemisphere around +z, the chapter's Eq. 15.2 with p = 1 / (2 pi).
inline glm::vec3 sample_uniform_hemisphere(float u1, float u2) {
  const float z = u1;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = float(2.0 * kPi) * u2;
  return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// Barycentrics (b1, b2) of a uniform point on a triangle (Osada et al. 2002). pdf = 1 / area.
inline glm::vec2 sample_triangle_barycentrics(float u1, float u2) {
  const float s = std::sqrt(u1);
  return glm::vec2(u2 * s, 1.0f - s);
}

// Veach's power heuristic (beta = 2) for the sample's `pdf` against the other strategy's.
// The pdfs of a tiny light reach 1e20, whose squares overflow float; then the same weight
// comes from the pdfs' quotient. The usual form stays where it is finite, keeping its bits.
inline float power_heuristic(float pdf, float other_pdf) {
  const float a = pdf * pdf, b = other_pdf * other_pdf;
  if (a + b < std::numeric_limits<float>::infinity() && a + b > 0.0f) return a / (a + b);
  if (!(pdf > 0.0f)) return 0.0f;
  const float ratio = other_pdf / pdf;
  return 1.0f / (1.0f + ratio * ratio);  // 0 when the ratio's square overflows
}

// The angle between unit vectors u and v, accurate near 0 and pi too (the arcsine of half the
// chord, where acos of the dot product loses half the digits).
inline float angle_between(const glm::vec3& u, const glm::vec3& v) {
  if (glm::dot(u, v) < 0.0f) return float(kPi) - 2.0f * std::asin(std::min(1.0f, glm::length(u + v) / 2.0f));
  return 2.0f * std::asin(std::min(1.0f, glm::length(v - u) / 2.0f));
}

// Solid angle of the spherical triangle of unit vectors a, b, c (Van Oosterom and Strackee
// 1983): tan(omega / 2) = |a . (b x c)| / (1 + a.b + b.c + c.a). Unlike the angle sum
// alpha + beta + gamma - pi, it keeps its relative precision for small triangles.
inline float spherical_triangle_area(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const float triple = std::abs(glm::dot(a, glm::cross(b, c)));
  return 2.0f * std::atan2(triple, 1.0f + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a));
}

// A direction uniform over the spherical triangle of unit vectors a, b, c whose solid angle is
// `area` (Arvo, "Stratified Sampling of Spherical Triangles", SIGGRAPH 1995): u1 picks the
// sub-triangle a, b, c' of solid angle u1 * area, c' on the arc from a to c; u2 picks the point
// on the arc from b to c' that splits the rest uniformly. pdf = 1 / area. Both steps are
// monotone in u, so strata of u stay strata of directions. Callers keep `area` well inside
// (0, 2 pi): the construction divides by quantities that vanish at either end.
inline glm::vec3 sample_spherical_triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float area,
                                           float u1, float u2) {
  // Unit vector along the part of `v` orthogonal to unit `axis`.
  auto orthogonal = [](const glm::vec3& v, const glm::vec3& axis) { return glm::normalize(v - glm::dot(v, axis) * axis); };
  // The triangle's angle at vertex a, between its great circles through b and through c.
  const float alpha = angle_between(glm::normalize(glm::cross(a, b)), glm::normalize(glm::cross(a, c)));
  const float cos_alpha = std::cos(alpha), sin_alpha = std::sin(alpha);
  // Arvo's s and t: sin and cos of (sub-area - alpha).
  const float sub_area = u1 * area;
  const float s = std::sin(sub_area - alpha), t = std::cos(sub_area - alpha);
  const float k1 = t - cos_alpha;
  const float k2 = s + sin_alpha * glm::dot(a, b);  // dot(a, b): cos of the side opposite c
  // cos of the arc from a to c' (Arvo's q).
  const float cos_arc = std::clamp(((k2 * t - k1 * s) * cos_alpha - k2) / ((k2 * s + k1 * t) * sin_alpha), -1.0f, 1.0f);
  const glm::vec3 c_sub = cos_arc * a + std::sqrt(std::max(0.0f, 1.0f - cos_arc * cos_arc)) * orthogonal(c, a);
  const float cos_theta = 1.0f - u2 * (1.0f - glm::dot(c_sub, b));
  return cos_theta * b + std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta)) * orthogonal(c_sub, b);
}

inline float luminance(const glm::vec3& rgb) { return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z; }
inline float max_component(const glm::vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

}  // namespace mcrt
