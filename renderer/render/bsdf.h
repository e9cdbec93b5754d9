#pragma once
// The three surfaces the scenes need, each exactly: Lambertian, ideal mirror, smooth dielectric.
// Directions point away from the surface; `wo` is toward the viewer.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/job.h"
#include "render/sampling_math.h"
#include "scene/scene_data.h"

namespace mcrt {

struct BsdfSample {
  glm::vec3 direction;  // wi, unit length
  glm::vec3 weight;     // f * |cos| / pdf
  float pdf;            // solid-angle pdf; meaningless when `specular`
  bool specular;        // a delta lobe: no light sampling, no MIS
};

// A direction for the next bounce, into `out`. `normal` is the front-face geometric normal.
// False when the sample carries no energy (grazing or below the surface). An out-parameter, as
// for Lights::sample: it stays in registers on the path tracer's hot loop.
bool sample_bsdf(const Material& material, const glm::vec3& normal, const glm::vec3& wo, glm::dvec2 u,
                 Hemisphere hemisphere, BsdfSample& out);

// Lambertian f = albedo / pi and the pdf `hemisphere` sampling would have given wi (cos_wi > 0).
inline glm::vec3 lambert_f(const Material& material) { return material.base_color * float(1.0 / kPi); }
// Inline: direct lighting asks for it at every shadow ray. In float with the constant folded:
// a double division here was 3 % of render time.
inline float lambert_pdf(float cos_wi, Hemisphere hemisphere) {
  return hemisphere == Hemisphere::cosine ? cos_wi * float(1.0 / kPi) : float(1.0 / (2.0 * kPi));
}

}  // namespace mcrt
