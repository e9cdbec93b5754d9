#include "render/path_tracer.h"

#include <glm/geometric.hpp>

#include "render/bsdf.h"
#include "render/dimensions.h"
#include "render/ray_offset.h"
#include "render/sampling_math.h"

namespace mcrt {
namespace {

bool is_black(const glm::vec3& v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }

}  // namespace

PathTracer::PathTracer(const SceneData& scene, const EmbreeScene& geometry, const Lights& lights,
                       const Sampler& sampler, const IntegratorSettings& settings, const glm::vec3& background)
    : scene_(scene),
      geometry_(geometry),
      lights_(lights),
      sampler_(sampler),
      settings_(settings),
      background_(background),
      depth_cap_(settings.max_depth == kUnboundedDepth ? kSafetyCapDepth : settings.max_depth) {}

glm::dvec3 PathTracer::radiance(const PixelSample& sample, const Ray& camera_ray, const SurfaceHit* first_hit,
                                ShadowBatch& shadows, RenderCounters& counters) const {
  ++counters.camera_paths;
  ++counters.camera_rays;
  // hide_emitters (Mitsuba 3's meaning): what the camera ray itself finds, an emitter or the
  // background, is black; light reached after a bounce is not touched.
  const bool shown = !settings_.hide_emitters;
  if (!first_hit) return shown ? glm::dvec3(background_) : glm::dvec3(0.0);
  const SurfaceHit& hit = *first_hit;
  const glm::vec3 wo = -camera_ray.direction;
  glm::dvec3 radiance = shown ? glm::dvec3(lights_.emitted(hit.triangle, wo)) : glm::dvec3(0.0);
  if (depth_cap_ == 0) {
    ++counters.depth_cut_paths;
    return radiance;
  }
  // Branching factor B: B independent continuations from the first hit, each weighted 1/B.
  const int branching = settings_.branching;
  glm::dvec3 branches(0.0);
  for (int b = 0; b < branching; ++b) branches += trace_branch(sample, hit, wo, b, shadows, counters);
  return radiance + branches / double(branching);
}

bool PathTracer::camera_sees_emitter(const Ray& camera_ray, const SurfaceHit* first_hit) const {
  if (!first_hit) return !is_black(background_);
  return !is_black(lights_.emitted(first_hit->triangle, -camera_ray.direction));
}

glm::dvec3 PathTracer::trace_branch(const PixelSample& sample, SurfaceHit hit, glm::vec3 wo, uint32_t branch,
                                    ShadowBatch& shadows, RenderCounters& counters) const {
  glm::dvec3 radiance(0.0);
  glm::vec3 throughput(1.0f);
  // The 1/B of branching, which radiance() applies to what this returns, for the filed terms.
  const float branch_weight = 1.0f / float(settings_.branching);
  for (int depth = 0;; ++depth) {
    const TriangleRecord& triangle = geometry_.triangle(hit.triangle);
    const Material& surface = scene_.materials[triangle.material];
    const glm::vec3& normal = triangle.normal;
    const uint32_t dimension = vertex_dimension(depth, branch, settings_.branching);

    if (settings_.nee && surface.kind == MaterialKind::lambertian && !lights_.empty()) {
      const glm::vec3 facing = glm::dot(wo, normal) >= 0.0f ? normal : -normal;
      direct_light(sample, dimension, hit, surface, facing, throughput * branch_weight, shadows, counters);
    }

    BsdfSample bsdf;
    if (!sample_bsdf(surface, normal, wo, sampler_.get_2d(sample, dimension + kBsdfOffset), settings_.hemisphere, bsdf) ||
        is_black(bsdf.weight))
      break;
    glm::vec3 next_throughput = throughput * bsdf.weight;
    if (settings_.roulette.mode != RouletteMode::off && depth >= settings_.roulette.start_depth) {
      // Eq. 15.3: continue with probability P and divide by P, so the estimate stays unbiased.
      const float survive = survival_probability(surface, next_throughput);
      if (!(sampler_.get_1d(sample, dimension + kRouletteOffset) < survive)) break;
      next_throughput *= 1.0f / survive;  // one division, not glm's three
    }
    throughput = next_throughput;

    const glm::vec3 origin =
        offset_ray_origin(hit.point, hit.error, glm::dot(bsdf.direction, normal) >= 0.0f ? normal : -normal);
    ++counters.bounce_rays;
    SurfaceHit next;
    if (!geometry_.intersect(origin, bsdf.direction, next)) {
      radiance += glm::dvec3(throughput * background_);
      break;
    }
    const glm::vec3 emitted = lights_.emitted(next.triangle, -bsdf.direction);
    if (!is_black(emitted)) {
      // With NEE, light sampling also finds this emitter from a diffuse vertex: combine by MIS,
      // or leave direct light to light sampling alone when MIS is off.
      float weight = 1.0f;
      if (settings_.nee && !bsdf.specular)
        weight = settings_.mis ? power_heuristic(bsdf.pdf, lights_.pdf_solid_angle(next.triangle, hit.point, next.point))
                               : 0.0f;
      radiance += glm::dvec3(throughput * emitted * weight);
    }
    hit = next;
    wo = -bsdf.direction;
    if (depth + 1 == depth_cap_) {
      ++(settings_.max_depth == kUnboundedDepth ? counters.safety_cap_paths : counters.depth_cut_paths);
      break;
    }
  }
  return radiance;
}

void PathTracer::direct_light(const PixelSample& sample, uint32_t dimension, const SurfaceHit& hit,
                              const Material& material, const glm::vec3& facing_normal, const glm::vec3& throughput,
                              ShadowBatch& shadows, RenderCounters& counters) const {
  LightSample light;
  if (!lights_.sample(hit.point, sampler_.get_2d(sample, dimension + kLightOffset), light) ||
      !(light.pdf_solid_angle > 0.0f))
    return;
  const float cos_surface = glm::dot(light.direction, facing_normal);
  if (cos_surface <= 0.0f) return;
  ++counters.shadow_rays;
  const float weight =
      settings_.mis ? power_heuristic(light.pdf_solid_angle, lambert_pdf(cos_surface, settings_.hemisphere)) : 1.0f;
  shadows.add(offset_ray_origin(hit.point, hit.error, facing_normal),
              offset_ray_origin(light.point, light.point_error, light.normal),
              throughput * lambert_f(material) * light.radiance * (cos_surface * weight / light.pdf_solid_angle));
}

float PathTracer::survival_probability(const Material& material, const glm::vec3& throughput) const {
  switch (settings_.roulette.mode) {
    case RouletteMode::fixed: return static_cast<float>(settings_.roulette.p);
    // The chapter's choice: P = albedo, so that 1 - P is the absorption probability.
    case RouletteMode::albedo:
      return material.kind == MaterialKind::dielectric ? 1.0f : std::min(1.0f, max_component(material.base_color));
    case RouletteMode::throughput: return std::clamp(max_component(throughput), 0.05f, 1.0f);
    case RouletteMode::off: return 1.0f;
  }
  return 1.0f;
}

}  // namespace mcrt
