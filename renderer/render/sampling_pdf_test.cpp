// Every sampling routine against the pdf it reports (chi_square_test_support.h): the hemisphere
// warps, BSDF sampling of each material, and light sampling (which light, where on it, and the
// solid-angle pdf Lights::pdf_solid_angle gives MIS). A pdf that is off by a constant, or a
// sampler that picks by one rule while reporting another's pdf, leaves the mean of a
// MIS-weighted estimator unchanged in simple scenes but fails here. Fixed seeds; significance
// 1e-4; pdf integrals within 1e-3 (smooth pdfs) or 1e-2 (lights, whose edges cut grid bins).
#include <cmath>

#include <gtest/gtest.h>

#include "render/bsdf.h"
#include "render/chi_square_test_support.h"
#include "render/embree_scene.h"
#include "render/lights.h"
#include "render/sampling_math.h"
#include "scene/gltf_loader.h"
#include "util/rng.h"

namespace mcrt {
namespace {

using testing::chi_square_of_directions;
using testing::DirectionGrid;

constexpr int kSamples = 100000;
constexpr double kInvPi = 1.0 / kPi;

glm::dvec2 uniform_2d(Pcg32& rng) {
  const double x = rng.next_double();
  return {x, rng.next_double()};
}

TEST(ChiSquare, UpperTailMatchesKnownQuantiles) {
  // Tabulated chi-square quantiles: P(X >= x) for dof k.
  EXPECT_NEAR(testing::chi_square_upper_tail(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(testing::chi_square_upper_tail(18.307038, 10), 0.05, 1e-6);
  EXPECT_NEAR(testing::chi_square_upper_tail(124.342113, 100), 0.05, 1e-6);
  EXPECT_NEAR(testing::chi_square_upper_tail(1.0, 2), std::exp(-0.5), 1e-12);  // k = 2: exp(-x/2)
  EXPECT_NEAR(testing::chi_square_upper_tail(600.0, 500), 0.00133, 1e-4);
}

TEST(ChiSquare, RejectsAWrongPdfAndSamplesOutsideTheSupport) {
  // Uniform samples on the sphere tested against a pdf that is uniform on the upper half only.
  const DirectionGrid grid(glm::dvec3(0, 0, 1), 8, 16);
  Pcg32 rng(5);
  double integral = 0.0;
  const auto uniform_sphere = [&](int, glm::dvec3& d) {
    const double z = 1.0 - 2.0 * rng.next_double(), phi = 2.0 * kPi * rng.next_double();
    const double r = std::sqrt(1.0 - z * z);
    d = {r * std::cos(phi), r * std::sin(phi), z};
    return true;
  };
  const auto upper = chi_square_of_directions(
      grid, 20000, uniform_sphere, [](const glm::dvec3& d) { return d.z > 0 ? 0.5 * kInvPi : 0.0; }, 2, integral);
  EXPECT_FALSE(upper.passed()) << upper.describe();
  const auto right = chi_square_of_directions(
      grid, 20000, uniform_sphere, [](const glm::dvec3&) { return 0.25 * kInvPi; }, 2, integral);
  EXPECT_TRUE(right.passed()) << right.describe();
  EXPECT_NEAR(integral, 1.0, 1e-9);
}

TEST(HemisphereWarps, CosineAndUniformFollowTheirDensities) {
  const DirectionGrid grid(glm::dvec3(0, 0, 1), 16, 32);
  for (bool cosine : {true, false}) {
    Pcg32 rng(cosine ? 11 : 12);
    double integral = 0.0;
    const auto result = chi_square_of_directions(
        grid, kSamples,
        [&](int, glm::dvec3& d) {
          const glm::dvec2 u = uniform_2d(rng);
          const float u1 = unit_float(u.x), u2 = unit_float(u.y);
          d = glm::dvec3(cosine ? sample_cosine_hemisphere(u1, u2) : sample_uniform_hemisphere(u1, u2));
          return true;
        },
        [&](const glm::dvec3& d) { return d.z <= 0.0 ? 0.0 : cosine ? d.z * kInvPi : 0.5 * kInvPi; }, 4, integral);
    EXPECT_TRUE(result.passed()) << (cosine ? "cosine " : "uniform ") << result.describe();
  }
}

TEST(LambertPdf, IntegratesToOneOverTheHemisphere) {
  const DirectionGrid grid(glm::dvec3(0, 0, 1), 64, 4);
  for (Hemisphere hemisphere : {Hemisphere::cosine, Hemisphere::uniform}) {
    const std::vector<double> integrals = grid.bin_integrals(
        [&](const glm::dvec3& d) { return d.z > 0.0 ? double(lambert_pdf(float(d.z), hemisphere)) : 0.0; }, 4);
    double total = 0.0;
    for (double v : integrals) total += v;
    EXPECT_NEAR(total, 1.0, 1e-3) << (hemisphere == Hemisphere::cosine ? "cosine" : "uniform");
  }
}

// Lambertian BSDF sampling through sample_bsdf, on a tilted surface seen from either side:
// directions follow lambert_pdf around the side facing wo, each sample reports that pdf, and
// its weight is f cos / pdf.
TEST(BsdfSampling, LambertianMatchesItsReportedPdf) {
  Material white;
  white.base_color = glm::vec3(0.7f, 0.5f, 0.3f);
  const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  for (Hemisphere hemisphere : {Hemisphere::cosine, Hemisphere::uniform}) {
    for (float side : {1.0f, -1.0f}) {
      const glm::vec3 facing = side * normal;
      const glm::vec3 wo = glm::normalize(facing + glm::vec3(0.4f, 0.2f, -0.1f) * side);
      const DirectionGrid grid(glm::dvec3(facing), 16, 32);
      Pcg32 rng(hemisphere == Hemisphere::cosine ? 21 : 22);
      const std::string label = std::string(hemisphere == Hemisphere::cosine ? "cosine" : "uniform") +
                                (side > 0 ? " front" : " back");
      int inconsistent = 0;
      double integral = 0.0;
      const auto pdf = [&](const glm::dvec3& d) {
        const double cos_wi = glm::dot(d, glm::dvec3(facing));
        return cos_wi > 0.0 ? double(lambert_pdf(float(cos_wi), hemisphere)) : 0.0;
      };
      const auto result = chi_square_of_directions(
          grid, kSamples,
          [&](int, glm::dvec3& d) {
            BsdfSample s;
            if (!sample_bsdf(white, normal, wo, uniform_2d(rng), hemisphere, s)) return false;
            d = glm::dvec3(s.direction);
            const float cos_wi = glm::dot(s.direction, facing);
            const glm::vec3 expected_weight = lambert_f(white) * cos_wi / s.pdf;
            // Tolerances relative to the largest pdf and weight: near the horizon cos_wi has
            // float rounding of its own, large relative to its value.
            const float largest_pdf = lambert_pdf(1.0f, hemisphere);
            const bool consistent = !s.specular && std::abs(s.pdf - float(pdf(d))) <= 1e-4f * largest_pdf &&
                                    glm::length(s.weight - expected_weight) <=
                                        1e-4f * glm::length(lambert_f(white)) / largest_pdf;
            inconsistent += !consistent;
            return true;
          },
          pdf, 4, integral);
      EXPECT_TRUE(result.passed()) << label << ": " << result.describe();
      EXPECT_EQ(inconsistent, 0) << label << ": samples whose pdf or weight disagree with lambert_pdf";
      EXPECT_NEAR(integral, 1.0, 1e-3) << label;
    }
  }
}

// A mirror is a delta lobe: one direction, the reflection about the side facing wo, weight the tint.
TEST(BsdfSampling, MirrorReflectsExactlyWithItsTint) {
  Material mirror;
  mirror.kind = MaterialKind::mirror;
  mirror.base_color = glm::vec3(0.9f, 0.8f, 0.7f);
  const glm::vec3 normal = glm::normalize(glm::vec3(0.1f, 1.0f, -0.2f));
  Pcg32 rng(31);
  for (const glm::vec3 wo_raw : {glm::vec3(0.5f, 0.7f, 0.1f), glm::vec3(-0.3f, -0.8f, 0.4f)}) {
    const glm::vec3 wo = glm::normalize(wo_raw);
    const glm::vec3 facing = glm::dot(wo, normal) >= 0.0f ? normal : -normal;
    for (int i = 0; i < 16; ++i) {
      BsdfSample s;
      ASSERT_TRUE(sample_bsdf(mirror, normal, wo, uniform_2d(rng), Hemisphere::cosine, s));
      EXPECT_TRUE(s.specular);
      // Reflection keeps the normal part of wo and reverses its tangential part.
      const glm::vec3 normal_part = glm::dot(wo, facing) * facing;
      EXPECT_LT(glm::length(s.direction - (normal_part - (wo - normal_part))), 1e-6f);
      EXPECT_EQ(s.weight, mirror.base_color);
    }
  }
}

// Fresnel reflectance of a smooth dielectric by the angle form of Fresnel's equations,
// R_s = sin^2(t - i) / sin^2(t + i), R_p = tan^2(t - i) / tan^2(t + i) (Born and Wolf, 1.5.3),
// independent of the renderer's cosine form. `eta` = n_t / n_i.
double fresnel_by_angles(double cos_i, double eta) {
  const double i = std::acos(cos_i);
  const double sin_t = std::sin(i) / eta;
  if (sin_t >= 1.0) return 1.0;
  const double t = std::asin(sin_t);
  if (i < 1e-9) return std::pow((eta - 1.0) / (eta + 1.0), 2);
  const double rs = std::pow(std::sin(t - i) / std::sin(t + i), 2);
  const double rp = std::pow(std::tan(t - i) / std::tan(t + i), 2);
  return 0.5 * (rs + rp);
}

// Glass has two delta lobes: the discrete check is that reflection is chosen with probability
// F (a binomial count within 4 standard deviations), that the reflected direction mirrors wo and
// the refracted one obeys Snell's law in the plane of incidence, with weights 1 and 1/eta^2.
TEST(BsdfSampling, GlassChoosesReflectionWithFresnelProbability) {
  Material glass;
  glass.kind = MaterialKind::dielectric;
  glass.ior = 1.5f;
  const glm::vec3 normal(0.0f, 0.0f, 1.0f);
  struct Case {
    float cos_o;   // signed: > 0 from outside (the front face)
    bool inside;
  };
  for (const Case c : {Case{0.9f, false}, Case{0.3f, false}, Case{-0.95f, true}, Case{-0.8f, true}, Case{-0.5f, true}}) {
    const float sin_o = std::sqrt(1.0f - c.cos_o * c.cos_o);
    const glm::vec3 wo(sin_o, 0.0f, c.cos_o);
    const glm::vec3 facing = c.cos_o > 0.0f ? normal : -normal;
    const double eta = c.inside ? 1.0 / 1.5 : 1.5;
    const double reflectance = fresnel_by_angles(std::abs(c.cos_o), eta);
    Pcg32 rng(41);
    constexpr int kTrials = 20000;
    int reflected = 0;
    for (int i = 0; i < kTrials; ++i) {
      BsdfSample s;
      ASSERT_TRUE(sample_bsdf(glass, normal, wo, uniform_2d(rng), Hemisphere::cosine, s));
      ASSERT_TRUE(s.specular);
      const bool is_reflection = glm::dot(s.direction, facing) > 0.0f;
      reflected += is_reflection;
      if (is_reflection) {
        EXPECT_NEAR(s.direction.x, -wo.x, 1e-6f);
        EXPECT_NEAR(s.direction.z, wo.z, 1e-6f);
        EXPECT_EQ(s.weight, glm::vec3(1.0f));
      } else {
        EXPECT_NEAR(s.direction.y, 0.0f, 1e-6f);  // in the plane of incidence
        EXPECT_LT(s.direction.x * wo.x, 0.0f);     // on the far side of the normal
        EXPECT_NEAR(std::abs(s.direction.x), sin_o / eta, 1e-5);  // Snell: sin t = sin i / eta
        EXPECT_NEAR(s.weight.x, 1.0 / (eta * eta), 1e-5);
      }
    }
    const double sd = std::sqrt(kTrials * reflectance * (1.0 - reflectance));
    EXPECT_NEAR(reflected, kTrials * reflectance, std::max(4.0 * sd, 0.5)) << "cos_o " << c.cos_o;
  }
}

// Light sampling, by area and by solid angle, in a scene of lights with unequal power per area
// (configs/scenes/multi-light):
// the directions Lights::sample draws from a shading point follow the solid-angle pdf that
// Lights::pdf_solid_angle reports for whatever a ray in that direction hits, each sample
// reports that same pdf, and the pdf integrates to 1 over the sphere (every light faces the point).
TEST(LightSampling, DirectionsFollowTheReportedSolidAnglePdf) {
  const SceneData scene = load_scene("configs/scenes/multi-light.gltf");
  const EmbreeScene geometry(scene);
  for (LightSampling strategy : {LightSampling::area, LightSampling::solid_angle}) {
    const Lights lights(scene, geometry, strategy);
    ASSERT_FALSE(lights.empty());
    const auto pdf_toward = [&](const glm::vec3& from, const glm::dvec3& d) {
      SurfaceHit hit;
      if (!geometry.intersect(from, glm::vec3(d), hit)) return 0.0;
      return double(lights.pdf_solid_angle(hit.triangle, from, hit.point));
    };
    for (const glm::vec3 from : {glm::vec3(0.0f, 0.001f, 0.0f), glm::vec3(1.6f, 0.5f, -0.7f)}) {
      const DirectionGrid grid(glm::dvec3(0, 1, 0), 32, 64);
      Pcg32 rng(51);
      int inconsistent = 0;
      double integral = 0.0;
      const auto result = chi_square_of_directions(
          grid, kSamples,
          [&](int, glm::dvec3& d) {
            LightSample s;
            if (!lights.sample(from, uniform_2d(rng), s)) return false;
            d = glm::dvec3(s.direction);
            const double reported = pdf_toward(from, d);
            inconsistent += !(std::abs(s.pdf_solid_angle - reported) <= 1e-3 * reported);
            return true;
          },
          [&](const glm::dvec3& d) { return pdf_toward(from, d); }, 4, integral, 32);
      EXPECT_TRUE(result.passed()) << (strategy == LightSampling::area ? "by area" : "by solid angle")
                                   << " from " << from.x << "," << from.y << "," << from.z << ": "
                                   << result.describe();
      // By solid angle each triangle of a light has its own pdf, and a ray cast at a point on one
      // triangle's edge may hit its neighbour: a few samples per mille, where a wrong pdf is all.
      EXPECT_LE(inconsistent, kSamples / 200) 
          << "samples whose pdf differs from pdf_solid_angle of their hit";
      EXPECT_NEAR(integral, 1.0, 1e-2);
    }
  }
}

}  // namespace
}  // namespace mcrt
