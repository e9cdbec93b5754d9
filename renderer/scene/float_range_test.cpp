// float_range.h: warnings quiet for scenes float resolves and one line with the count for
// subnormal coordinates or triangles narrower than float's spacing; the exact power-of-two
// rescaling to a unit extent.
#include "scene/float_range.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mcrt {
namespace {

// One triangle of size `size` at `at`, and a camera at `at` - 2 size along z.
SceneData triangle_at(const glm::vec3& at, float size) {
  SceneData scene;
  scene.positions = {at, at + glm::vec3(size, 0.0f, 0.0f), at + glm::vec3(0.0f, size, 0.0f)};
  scene.triangles = {glm::uvec3(0, 1, 2)};
  scene.triangle_material = {0};
  scene.materials = {Material{}};
  PerspectiveCamera camera;
  camera.world_from_camera[3] = glm::dvec4(glm::dvec3(at) - glm::dvec3(0.0, 0.0, 2.0 * size), 1.0);
  scene.cameras = {camera};
  return scene;
}

TEST(FloatRange, QuietForEveryScaleFloatHoldsNormally) {
  for (float size : {1e-30f, 1e-12f, 1.0f, 1e12f, 1e30f})
    EXPECT_TRUE(float_range_warnings(triangle_at({}, size)).empty()) << size;
  // At 1e5 from the origin a float step is 0.0078: a triangle of 1 spans 128 of them.
  EXPECT_TRUE(float_range_warnings(triangle_at(glm::vec3(1e5f), 1.0f)).empty());
}

TEST(FloatRange, WarnsOfSubnormalCoordinates) {
  const std::vector<std::string> warnings = float_range_warnings(triangle_at({}, 1e-40f));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("2 vertex coordinates under float's smallest normal", 0), 0u) << warnings[0];
}

TEST(FloatRange, WarnsOfTrianglesNarrowerThanFloatsSpacing) {
  // At 1e5 a float step is 0.0078: a triangle of 0.05 spans 6 of them.
  const std::vector<std::string> warnings = float_range_warnings(triangle_at(glm::vec3(1e5f), 0.05f));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("1 triangles narrower than 16 float steps", 0), 0u) << warnings[0];
}

TEST(FloatRange, ScalesToAUnitExtentByAPowerOfTwoExactly) {
  for (float size : {1e-12f, 3e-5f, 1.0f, 560.0f, 5.6e14f}) {
    SceneData scene = triangle_at(glm::vec3(0.25f * size), size);
    const SceneData original = scene;
    const double scale = scale_to_unit_extent(scene);
    int exponent = 0;
    EXPECT_EQ(std::frexp(scale, &exponent), 0.5) << size;  // a power of two
    const float extent = scene.positions[1].x - scene.positions[0].x;
    EXPECT_GE(extent, 1.0f) << size;
    EXPECT_LT(extent, 2.0f) << size;
    for (size_t i = 0; i < scene.positions.size(); ++i)
      for (int axis = 0; axis < 3; ++axis)  // exact: scaling back gives the file's floats
        EXPECT_EQ(double(scene.positions[i][axis]) / scale, double(original.positions[i][axis])) << size;
    EXPECT_EQ(scene.cameras[0].world_from_camera[3].z, original.cameras[0].world_from_camera[3].z * scale);
  }
}

}  // namespace
}  // namespace mcrt
