#include "scene/float_range.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace mcrt {
namespace {

double largest_coordinate(const glm::dvec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

}  // namespace

std::vector<std::string> float_range_warnings(const SceneData& scene) {
  std::vector<std::string> warnings;
  if (scene.triangles.empty()) return warnings;
  glm::dvec3 low(std::numeric_limits<double>::max()), high(-std::numeric_limits<double>::max());
  size_t narrow = 0;
  const double epsilon = std::numeric_limits<float>::epsilon();
  for (const glm::uvec3& triangle : scene.triangles) {
    const glm::dvec3 a(scene.positions[triangle[0]]), b(scene.positions[triangle[1]]), c(scene.positions[triangle[2]]);
    low = glm::min(low, glm::min(a, glm::min(b, c)));
    high = glm::max(high, glm::max(a, glm::max(b, c)));
    const double shortest = std::min({glm::length(b - a), glm::length(c - a), glm::length(c - b)});
    const double coordinate = std::max({largest_coordinate(a), largest_coordinate(b), largest_coordinate(c)});
    narrow += shortest < kMinEdgeInFloatSteps * epsilon * coordinate;
  }
  size_t subnormal = 0;
  for (const glm::uvec3& triangle : scene.triangles)
    for (int corner = 0; corner < 3; ++corner)
      for (int axis = 0; axis < 3; ++axis) {
        const double c = std::abs(double(scene.positions[triangle[corner]][axis]));
        subnormal += c > 0.0 && c < kSmallestNormal;
      }
  if (subnormal > 0) {
    warnings.push_back(std::to_string(subnormal) +
                       " vertex coordinates under float's smallest normal number (1.2e-38): rounded to fewer than "
                       "24 bits, the geometry is not the file's; scale the scene up");
  }
  if (narrow > 0) {
    warnings.push_back(std::to_string(narrow) +
                       " triangles narrower than 16 float steps at their coordinates (float's spacing there "
                       "is too coarse for them): rays may pass through them; move the scene nearer the origin");
  }
  return warnings;
}

double unit_extent_scale(const SceneData& scene) {
  float extent = 0.0f;
  if (scene.triangles.empty()) return 1.0;
  glm::vec3 low(std::numeric_limits<float>::max()), high(-std::numeric_limits<float>::max());
  for (const glm::uvec3& triangle : scene.triangles)
    for (int corner = 0; corner < 3; ++corner) {
      low = glm::min(low, scene.positions[triangle[corner]]);
      high = glm::max(high, scene.positions[triangle[corner]]);
    }
  for (int axis = 0; axis < 3; ++axis) extent = std::max(extent, float(double(high[axis]) - double(low[axis])));
  if (!(extent > 0.0f) || !std::isfinite(extent)) return 1.0;
  // extent * scale in [1, 2); within float's exponent range however small the extent.
  return std::ldexp(1.0, std::clamp(-std::ilogb(extent), -120, 120));
}

double scale_to_unit_extent(SceneData& scene) {
  const double scale = unit_extent_scale(scene);
  if (scale == 1.0) return scale;
  const auto factor = static_cast<float>(scale);
  for (glm::vec3& p : scene.positions) p *= factor;
  for (PerspectiveCamera& camera : scene.cameras) camera.world_from_camera[3] = glm::dvec4(glm::dvec3(camera.world_from_camera[3]) * scale, 1.0);
  return scale;
}

}  // namespace mcrt
