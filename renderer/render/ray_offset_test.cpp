// offset_ray_origin's two regimes, exactly: a fixed number of float steps away from the
// origin region, a fixed distance inside it (Waechter and Binder's constants, ray_offset.h).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "render/ray_offset.h"

namespace mcrt {
namespace {

int32_t float_steps(float from, float to) { return std::bit_cast<int32_t>(to) - std::bit_cast<int32_t>(from); }

TEST(RayOffset, MovesAFixedNumberOfFloatStepsOutsideTheOriginRegion) {
  // From 1/32 (the region's edge belongs outside it) up to 1e5: 256 steps along a unit axis,
  // half as many along a diagonal component of 0.5, away from zero on either side.
  for (float coordinate : {1.0f / 32.0f, 0.5f, 3.0f, 1e5f}) {
    for (float sign : {1.0f, -1.0f}) {
      const glm::vec3 p(sign * coordinate, sign * coordinate, sign * coordinate);
      const glm::vec3 moved = offset_ray_origin(p, glm::vec3(sign, 0.5f * sign, 0.0f));
      EXPECT_EQ(float_steps(p.x, moved.x), 256) << coordinate << " sign " << sign;
      EXPECT_EQ(float_steps(p.y, moved.y), 128) << coordinate << " sign " << sign;
      EXPECT_EQ(moved.z, p.z);
    }
  }
}

TEST(RayOffset, MovesAFixedDistanceInsideTheOriginRegion) {
  // Below 1/32 float steps are too fine to escape a surface: 1/65536 along the normal instead.
  for (float coordinate : {0.0f, 1e-6f, 0.03f}) {
    const glm::vec3 p(coordinate);
    const glm::vec3 moved = offset_ray_origin(p, glm::vec3(1.0f, -1.0f, 0.0f));
    EXPECT_EQ(moved.x, coordinate + 1.0f / 65536.0f) << coordinate;
    EXPECT_EQ(moved.y, coordinate - 1.0f / 65536.0f) << coordinate;
    EXPECT_EQ(moved.z, coordinate);
  }
}

}  // namespace
}  // namespace mcrt
