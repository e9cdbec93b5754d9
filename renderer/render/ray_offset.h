#pragma once
// Spawning rays off a surface without self-intersection, at any scene scale, as pbrt-v4 does
// (Pharr, Jakob and Humphreys, "Physically Based Rendering", 4th ed., §6.8): a hit point
// computed in float lies within a known distance of the true surface, so the ray's origin is
// moved along the geometric normal by that bound, then one float step further to undo the
// rounding of the move itself. The bound scales with the coordinates, so the same argument
// protects a box of 1e-12 m and one of 1e12 m; no absolute epsilon is involved.
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace mcrt {

// A shadow segment from one offset point to another is tested over t in (0, 1 - this), as
// pbrt-v4's SpawnRayTo does (ShadowEpsilon): the segment's direction, to - from, is rounded at
// the scale of its length, which can undo an offset at the light's end that is small beside it
// (a light at y = 1e-3 seen from y = -10), and the light's own plane is then hit at t = 1.
inline constexpr float kShadowEpsilon = 1e-4f;

// Higham's gamma(n) = n u / (1 - n u), u = 2^-24 (half of float's epsilon): the relative error
// bound of a chain of n float roundings (pbrt-v4 §6.8.1, Eq. 6.27).
constexpr float float_error_gamma(int n) {
  constexpr float unit_roundoff = std::numeric_limits<float>::epsilon() * 0.5f;
  return float(n) * unit_roundoff / (1.0f - float(n) * unit_roundoff);
}

// The bound, per coordinate, on how far the float value of p0 + u * edge1 + v * edge2 can lie
// from the plane of the triangle (p0, p1, p2), where edge1 = p1 - p0 and edge2 = p2 - p0 were
// themselves rounded to float. Every pair (u, v), exact or not, names a point of that plane, so
// only the arithmetic counts: one rounding per edge, one per product and two for the sums, each
// relative to the terms |p0|, |u edge1|, |v edge2| (pbrt-v4 §6.8.5 bounds b0 p0 + b1 p1 + b2 p2
// the same way, with gamma(7)). gamma(7) here too: two roundings of margin for the bound's own
// arithmetic and for the intersector's.
inline glm::vec3 interpolation_error(const glm::vec3& p0, const glm::vec3& edge1, const glm::vec3& edge2, float u,
                                     float v) {
  return float_error_gamma(7) * (glm::abs(p0) + glm::abs(u * edge1) + glm::abs(v * edge2));
}

// `p`, whose coordinates are within `error` of the surface with unit geometric normal `n`, moved
// off the surface to the side `n` points to. The move is the error box's extent along n (pbrt-v4
// Eq. 6.29), so the moved point is outside the box's slab of the surface; each coordinate n has
// is then stepped one float further along n so that rounding the sum cannot pull it back.
// Unlike pbrt-v4, which steps only coordinates the move changed, this steps them where the
// bound is 0 too, so that a point computed exactly (on the plane y = 0) leaves its surface.
inline glm::vec3 offset_ray_origin(const glm::vec3& p, const glm::vec3& error, const glm::vec3& n) {
  const float distance = glm::dot(glm::abs(n), error);
  glm::vec3 moved = p + distance * n;
  for (int i = 0; i < 3; ++i) {
    if (n[i] > 0.0f) moved[i] = std::nextafter(moved[i], std::numeric_limits<float>::infinity());
    if (n[i] < 0.0f) moved[i] = std::nextafter(moved[i], -std::numeric_limits<float>::infinity());
  }
  return moved;
}

}  // namespace mcrt
