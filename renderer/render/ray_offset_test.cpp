// offset_ray_origin and interpolation_error (ray_offset.h), exactly: the move is the error
// bound's extent along the normal plus one float step, it scales with the scene, and it leaves
// every interpolated hit point strictly on the side it was asked for, from 1e-12 to 1e12.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <glm/geometric.hpp>

#include "render/ray_offset.h"

namespace mcrt {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

TEST(RayOffset, GammaIsHighamsBound) {
  const double u = std::ldexp(1.0, -24);
  EXPECT_EQ(float_error_gamma(7), float(7.0 * u / (1.0 - 7.0 * u)));
  EXPECT_EQ(float_error_gamma(0), 0.0f);
}

TEST(RayOffset, MovesByTheErrorAlongTheNormalThenOneFloatStep) {
  const glm::vec3 p(1.0f, 2.0f, 0.0f);
  const glm::vec3 error(1e-7f, 2e-7f, 3e-7f);
  // Along +z: the error box's extent along z is 3e-7; x and y stay put.
  const glm::vec3 up = offset_ray_origin(p, error, glm::vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(up.x, 1.0f);
  EXPECT_EQ(up.y, 2.0f);
  EXPECT_EQ(up.z, std::nextafter(0.0f + 3e-7f, kInfinity));
  // Along -x: the move is negative, and so is the step.
  const glm::vec3 back = offset_ray_origin(p, error, glm::vec3(-1.0f, 0.0f, 0.0f));
  EXPECT_EQ(back.x, std::nextafter(1.0f - 1e-7f, -kInfinity));
  EXPECT_EQ(back.y, 2.0f);
  EXPECT_EQ(back.z, 0.0f);
  // A diagonal normal: distance = |n| . error, split over the components it has.
  const glm::vec3 n = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
  const float distance = n.x * error.x + n.y * error.y;
  const glm::vec3 diagonal = offset_ray_origin(p, error, n);
  EXPECT_EQ(diagonal.x, std::nextafter(p.x + distance * n.x, kInfinity));
  EXPECT_EQ(diagonal.y, std::nextafter(p.y + distance * n.y, kInfinity));
  EXPECT_EQ(diagonal.z, 0.0f);
}

TEST(RayOffset, AnExactPointStillLeavesItsSurfaceByOneFloatStep) {
  // A light on the plane y = 0 has no error in y; its offset point is one float below it.
  const glm::vec3 on_plane(0.25f, 0.0f, -0.5f);
  const glm::vec3 moved = offset_ray_origin(on_plane, glm::vec3(0.0f), glm::vec3(0.0f, -1.0f, 0.0f));
  EXPECT_EQ(moved.x, 0.25f);
  EXPECT_EQ(moved.y, -std::numeric_limits<float>::denorm_min());
  EXPECT_EQ(moved.z, -0.5f);
}

TEST(RayOffset, ErrorBoundIsGammaSevenOfTheTerms) {
  const glm::vec3 p0(-1.0f, 2.0f, 4.0f), edge1(2.0f, 0.0f, -8.0f), edge2(0.0f, 4.0f, 2.0f);
  const glm::vec3 bound = interpolation_error(p0, edge1, edge2, 0.25f, 0.5f);
  EXPECT_EQ(bound.x, float_error_gamma(7) * (1.0f + 0.5f + 0.0f));
  EXPECT_EQ(bound.y, float_error_gamma(7) * (2.0f + 0.0f + 2.0f));
  EXPECT_EQ(bound.z, float_error_gamma(7) * (4.0f + 2.0f + 1.0f));
}

TEST(RayOffset, ScalesExactlyWithTheScene) {
  // Scaling by a power of two is exact in float, and so is everything the offset does with it:
  // the offset point of the scaled hit is the scaled offset point, at 2^-40 (1e-12) as at 2^40.
  const glm::vec3 p0(0.3f, -0.7f, 0.2f), edge1(0.5f, 0.1f, -0.2f), edge2(-0.1f, 0.4f, 0.3f);
  const glm::vec3 n = glm::normalize(glm::cross(edge1, edge2));
  const float u = 0.3f, v = 0.45f;
  const glm::vec3 p = p0 + u * edge1 + v * edge2;
  const glm::vec3 moved = offset_ray_origin(p, interpolation_error(p0, edge1, edge2, u, v), n);
  for (int exponent : {-40, -20, -1, 1, 20, 40}) {
    const float s = std::ldexp(1.0f, exponent);
    const glm::vec3 sp0 = s * p0, se1 = s * edge1, se2 = s * edge2;
    const glm::vec3 sp = sp0 + u * se1 + v * se2;
    const glm::vec3 scaled = offset_ray_origin(sp, interpolation_error(sp0, se1, se2, u, v), n);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(scaled[i], s * moved[i]) << "2^" << exponent << " axis " << i;
  }
}

// Signed distance of `q` from the plane of (p0, p1, p2), in double: exact enough to judge a
// float offset, whose size is 1e-7 of the coordinates against double's 1e-16.
double signed_distance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2, const glm::vec3& q) {
  const glm::dvec3 normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  return glm::dot(glm::dvec3(q) - p0, normal);
}

TEST(RayOffset, EveryHitPointLeavesItsPlaneOnTheAskedSideAtEveryScale) {
  // Random triangles of size 1 at distance up to 4 from the origin, scaled from 1e-12 to
  // 1e12, and random barycentrics: the offset point lies strictly on the normal's side (and
  // strictly on the other side for -n), never on the plane or behind it.
  std::mt19937 random(7);
  std::uniform_real_distribution<float> coordinate(-4.0f, 4.0f), unit(0.0f, 1.0f);
  for (double scale : {1e-12, 1e-8, 1e-4, 1.0, 1e4, 1e8, 1e12}) {
    int wrong_side = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const glm::vec3 center(coordinate(random), coordinate(random), coordinate(random));
      glm::vec3 vertex[3];
      for (glm::vec3& corner : vertex)
        corner = glm::vec3(scale * glm::dvec3(center + glm::vec3(unit(random), unit(random), unit(random))));
      const glm::vec3 edge1 = vertex[1] - vertex[0], edge2 = vertex[2] - vertex[0];
      const glm::dvec3 cross = glm::cross(glm::dvec3(vertex[1]) - glm::dvec3(vertex[0]),
                                          glm::dvec3(vertex[2]) - glm::dvec3(vertex[0]));
      if (glm::length(cross) < 1e-3 * scale * scale) continue;  // a sliver: its normal is ill-defined
      const glm::vec3 n(glm::normalize(cross));
      float u = unit(random), v = unit(random);
      if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
      const glm::vec3 p = vertex[0] + u * edge1 + v * edge2;
      const glm::vec3 error = interpolation_error(vertex[0], edge1, edge2, u, v);
      const glm::vec3 front = offset_ray_origin(p, error, n), back = offset_ray_origin(p, error, -n);
      wrong_side += !(signed_distance(vertex[0], vertex[1], vertex[2], front) > 0.0);
      wrong_side += !(signed_distance(vertex[0], vertex[1], vertex[2], back) < 0.0);
    }
    EXPECT_EQ(wrong_side, 0) << "scale " << scale;
  }
}

}  // namespace
}  // namespace mcrt
