// Light sampling: the same power gives the same image at any light size float can represent
// (issue 11, item 6) and warns below that; solid-angle sampling (Arvo 1995) integrates to 1,
// agrees with area sampling in the mean and beats it near the light. Statistical checks use
// fixed seeds and a tolerance of 4 standard errors.
#include <cmath>

#include <gtest/gtest.h>

#include <limits>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "render/lights.h"
#include "render/render_test_support.h"
#include "render/sampling_math.h"
#include "util/rng.h"

namespace mcrt {
namespace {

using testing::image_mean;

constexpr double kSigmas = 4.0;

void add_square(SceneData& scene, const glm::vec3& center, float half, float y_offset, uint32_t material, bool down) {
  const auto base = static_cast<uint32_t>(scene.positions.size());
  for (const glm::vec2 corner : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
    scene.positions.push_back(center + glm::vec3(half * corner.x, y_offset, half * corner.y));
  // Counter-clockwise seen from below emits downward (-y).
  const glm::uvec3 first = down ? glm::uvec3(0, 1, 2) : glm::uvec3(0, 2, 1);
  const glm::uvec3 second = down ? glm::uvec3(0, 2, 3) : glm::uvec3(0, 3, 2);
  for (const glm::uvec3& t : {first, second}) {
    scene.triangles.push_back(glm::uvec3(base) + t);
    scene.triangle_material.push_back(material);
  }
}

// A square light of half-size `half` centred on `center`, facing down with power independent
// of its size, over a white floor 10 below; the camera looks down at the floor from just
// under the light, so it never sees the light itself.
SceneData light_over_floor(const glm::vec3& center, float half) {
  SceneData scene;
  Material white{"white", MaterialKind::lambertian, glm::vec3(0.5f)};
  Material light{"light", MaterialKind::lambertian, glm::vec3(0.0f)};
  light.emission = glm::vec3(0.04f / (4.0f * half * half));  // radiance x area = 0.04 at every size
  scene.materials = {white, light};
  add_square(scene, center, 20.0f, -10.0f, 0, /*down=*/false);
  add_square(scene, center, half, 0.0f, 1, /*down=*/true);
  // glTF cameras look down local -z: a -90 degree turn about x points it at -y.
  const glm::dmat4 world_from_camera =
      glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(center) + glm::dvec3(0.0, -1.0, 0.0)),
                  -kPi / 2.0, glm::dvec3(1.0, 0.0, 0.0));
  scene.cameras.push_back({"down", world_from_camera, 0.6});
  return scene;
}

testing::Rendered render_direct_light(const SceneData& scene, const std::string& light_sampling) {
  // parse_job wants an existing scene file; the scene rendered is `scene`, built above.
  const Job job = parse_job({{"scene", "configs/scenes/cornell-box.gltf"},
                             {"resolution", {16, 16}},
                             {"spp", 16},
                             {"seed", 5},
                             {"integrator", {{"max_depth", 1}, {"light_sampling", light_sampling}}}});
  const Renderer renderer(job, scene);
  RenderCounters counters;
  Film film = renderer.render(2, counters);
  return {std::move(film), counters};
}

TEST(TinyLight, SamePowerGivesTheSameImageDownToHalfSize1e10) {
  // Before: at half-size 1e-10 the light's solid-angle pdf (~1e20) squared overflowed float in
  // the power heuristic, every light sample became NaN and was discarded: a black image.
  const SceneData reference_scene = light_over_floor(glm::vec3(0.0f), 1e-1f);
  for (const char* mode : {"area", "solid_angle"}) {
    const testing::Rendered reference = render_direct_light(reference_scene, mode);
    const testing::ImageMean expected = image_mean(reference.film, 0);
    ASSERT_GT(expected.mean, 0.0);
    for (float half = 1e-2f; half >= 1e-10f; half *= 0.1f) {
      const SceneData scene = light_over_floor(glm::vec3(0.0f), half);
      const testing::Rendered r = render_direct_light(scene, mode);
      const testing::ImageMean got = image_mean(r.film, 0);
      EXPECT_NEAR(got.mean, expected.mean, kSigmas * std::hypot(got.standard_error, expected.standard_error))
          << mode << " half-size " << half;
      EXPECT_EQ(r.counters.discarded_samples, 0u) << mode << " half-size " << half;
      EXPECT_TRUE(Lights(scene, EmbreeScene(scene)).warnings().empty()) << half;
    }
  }
}

TEST(TinyLight, WarnsWhereFloatCannotRepresentTheLight) {
  // At the Cornell box's light (coordinates ~300) a float step is 3e-5: a light 1e-4 wide
  // spans 3 of them, and its area, so its power, is off by tens of percent.
  const SceneData rounded = light_over_floor(glm::vec3(278.0f, 548.0f, 279.0f), 5e-5f);
  const EmbreeScene rounded_geometry(rounded);
  ASSERT_EQ(Lights(rounded, rounded_geometry).warnings().size(), 1u);
  EXPECT_NE(Lights(rounded, rounded_geometry).warnings()[0].find("too small for float"), std::string::npos);
  // Near the origin float holds a half-size of 1e-19, but not its pdf at distance 40 (~1e40).
  const SceneData overflowing = light_over_floor(glm::vec3(0.0f), 1e-19f);
  const EmbreeScene overflowing_geometry(overflowing);
  ASSERT_EQ(Lights(overflowing, overflowing_geometry).warnings().size(), 1u);
  EXPECT_NE(Lights(overflowing, overflowing_geometry).warnings()[0].find("overflows"), std::string::npos);
}

TEST(TinyLight, AFarWallOrAStrayVertexLosesNoLightAndSaysNone) {
  // Renderer 0.4.0 took the pdf's overflow at the scene's farthest point for a lost light: a
  // wall 1e15 away, or an Inf vertex of a dropped triangle, made an ordinary light "lost".
  SceneData far = light_over_floor(glm::vec3(0.0f), 1e-4f);
  add_square(far, glm::vec3(1e15f, 0.0f, 0.0f), 1e14f, 0.0f, 0, /*down=*/false);
  EXPECT_TRUE(Lights(far, EmbreeScene(far)).warnings().empty());
  SceneData stray = light_over_floor(glm::vec3(0.0f), 1e-4f);
  stray.positions.push_back(glm::vec3(std::numeric_limits<float>::infinity()));  // no triangle uses it
  EXPECT_TRUE(Lights(stray, EmbreeScene(stray)).warnings().empty());
}

TEST(TinyLight, ALightWhoseAreaFloatCannotHoldWarns) {
  // Half-size 1e-25: an area of 4e-50, zero in float, so zero power; 0.4.0 said nothing.
  const SceneData lost = light_over_floor(glm::vec3(0.0f), 1e-25f);
  const std::vector<std::string> warnings = Lights(lost, EmbreeScene(lost)).warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("under float's smallest normal number"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("direct light is lost"), std::string::npos) << warnings[0];
}

// Irradiance at `p` (normal `n`) from a polygon of uniform radiance `radiance`: Lambert's
// formula E = L / 2 * sum over edges of (angle subtended) * (n . unit edge-plane normal).
double polygon_irradiance(const std::vector<glm::dvec3>& polygon, const glm::dvec3& p, const glm::dvec3& n,
                          double radiance) {
  double sum = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec3 a = glm::normalize(polygon[i] - p), b = glm::normalize(polygon[(i + 1) % polygon.size()] - p);
    sum += std::acos(glm::dot(a, b)) * glm::dot(n, glm::normalize(glm::cross(a, b)));
  }
  return radiance / 2.0 * std::abs(sum);
}

struct Estimate {
  double mean, variance;  // of one sample
};

// Irradiance at `p`, normal up, by `count` light samples of independent uniform u.
Estimate irradiance(const Lights& lights, const glm::vec3& p, int count) {
  Pcg32 rng(9);
  double sum = 0.0, sum_squares = 0.0;
  for (int i = 0; i < count; ++i) {
    LightSample s;
    double value = 0.0;
    const glm::dvec2 u(rng.next_double(), rng.next_double());
    if (lights.sample(p, u, s) && s.pdf_solid_angle > 0.0f)
      value = s.radiance.x * std::max(0.0f, s.direction.y) / s.pdf_solid_angle;
    sum += value;
    sum_squares += value * value;
  }
  const double mean = sum / count;
  return {mean, sum_squares / count - mean * mean};
}

TEST(SolidAngleSampling, AgreesWithAreaSamplingAndTheClosedFormWithLessVarianceNearTheLight) {
  // A unit square light, points 0.3 below it: off-centre, under an edge, beyond it.
  const SceneData scene = light_over_floor(glm::vec3(0.0f), 0.5f);
  const EmbreeScene geometry(scene);
  const Lights area(scene, geometry, LightSampling::area), solid(scene, geometry, LightSampling::solid_angle);
  const std::vector<glm::dvec3> square = {{-0.5, 0, -0.5}, {0.5, 0, -0.5}, {0.5, 0, 0.5}, {-0.5, 0, 0.5}};
  const double radiance = 0.04 / (4.0 * 0.25);
  constexpr int kCount = 1 << 14;
  for (const glm::vec3 p : {glm::vec3(0.1f, -0.3f, 0.2f), glm::vec3(0.5f, -0.3f, 0.0f), glm::vec3(0.8f, -0.3f, 0.6f)}) {
    const double exact = polygon_irradiance(square, glm::dvec3(p), glm::dvec3(0, 1, 0), radiance);
    const Estimate by_area = irradiance(area, p, kCount), by_solid_angle = irradiance(solid, p, kCount);
    EXPECT_NEAR(by_area.mean, exact, kSigmas * std::sqrt(by_area.variance / kCount)) << p.x;
    EXPECT_NEAR(by_solid_angle.mean, exact, kSigmas * std::sqrt(by_solid_angle.variance / kCount)) << p.x;
    // Measured (seed 9): 10.7x (inside), 3.8x (under the edge), 24.8x (beyond it) lower variance.
    EXPECT_LT(by_solid_angle.variance, 0.8 * by_area.variance) << p.x;
  }
}

TEST(SolidAngleSampling, PdfIntegratesToOneOverTheSphere) {
  // The integral over directions of pdf_solid_angle, as an integral over the light's points
  // (d omega = cos_light / r^2 dA), by the midpoint rule on a fine grid of each triangle.
  const SceneData scene = light_over_floor(glm::vec3(0.0f), 0.5f);
  const EmbreeScene geometry(scene);
  const uint32_t first_light_triangle = 2;  // after the floor's two
  for (const LightSampling mode : {LightSampling::area, LightSampling::solid_angle}) {
    const Lights lights(scene, geometry, mode);
    // Near (solid-angle sampling applies) and far (it falls back to area sampling).
    for (const glm::vec3 from : {glm::vec3(0.2f, -0.4f, 0.1f), glm::vec3(30.0f, -40.0f, 0.0f)}) {
      double integral = 0.0;
      constexpr int kCells = 400;
      for (uint32_t t = first_light_triangle; t < first_light_triangle + 2; ++t) {
        const TriangleRecord& triangle = geometry.triangle(t);
        const double cell_area = triangle.area / (kCells * kCells);
        // kCells^2 congruent sub-triangles: upright ones at (i + 1/3, j + 1/3), inverted at (i + 2/3, j + 2/3).
        for (int i = 0; i < kCells; ++i)
          for (int j = 0; i + j < kCells; ++j)
            for (int inverted = 0; inverted < (i + j + 1 < kCells ? 2 : 1); ++inverted) {
              const float offset = inverted ? 2.0f / 3.0f : 1.0f / 3.0f;
              const glm::vec3 point = triangle.p0 + (float(i) + offset) / kCells * triangle.edge1 +
                                      (float(j) + offset) / kCells * triangle.edge2;
              const glm::dvec3 d = glm::dvec3(point) - glm::dvec3(from);
              const double r2 = glm::dot(d, d);
              const double cos_light = std::abs(glm::dot(d, glm::dvec3(triangle.normal))) / std::sqrt(r2);
              integral += lights.pdf_solid_angle(t, from, point) * cos_light / r2 * cell_area;
            }
      }
      EXPECT_NEAR(integral, 1.0, 2e-3) << int(mode) << " from " << from.x;
    }
  }
}

TEST(SolidAngleSampling, DirectLightRenderHasTheSameMeanAsAreaSampling) {
  const auto job = [](const char* mode) {
    return nlohmann::json{{"scene", "configs/scenes/cornell-box.gltf"},
                          {"resolution", {24, 24}},
                          {"spp", 16},
                          {"seed", 2},
                          {"integrator", {{"max_depth", 1}, {"light_sampling", mode}}}};
  };
  const testing::Rendered area = testing::render_job(job("area")), solid = testing::render_job(job("solid_angle"));
  for (int c = 0; c < 3; ++c) {
    const testing::ImageMean a = image_mean(area.film, c), b = image_mean(solid.film, c);
    EXPECT_NEAR(a.mean, b.mean, kSigmas * std::hypot(a.standard_error, b.standard_error)) << c;
  }
  EXPECT_EQ(solid.counters.discarded_samples, 0u);
}

}  // namespace
}  // namespace mcrt
