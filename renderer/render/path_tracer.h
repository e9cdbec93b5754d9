#pragma once
// Path tracing (the chapter's Sec. 15.2): the MC estimator of Eq. 15.2 applied recursively,
// Russian roulette with 1/P compensation (Eq. 15.3), a branching factor at the first hit, and
// optional next-event estimation combined with BSDF sampling by MIS (power heuristic,
// Veach and Guibas 1995).
#include <glm/vec3.hpp>

#include "render/camera.h"
#include "render/embree_scene.h"
#include "render/job.h"
#include "render/lights.h"
#include "render/render_counters.h"
#include "render/shadow_batch.h"
#include "samplers/sampler.h"
#include "scene/scene_data.h"

namespace mcrt {

class PathTracer {
 public:
  PathTracer(const SceneData& scene, const EmbreeScene& geometry, const Lights& lights, const Sampler& sampler,
             const IntegratorSettings& settings, const glm::vec3& background);

  // One camera sample's radiance estimate along `camera_ray`, whose closest hit `first_hit` the
  // caller traced in a packet with its neighbours (nullptr: the ray left the scene). All but
  // the direct-light terms, which wait in `shadows` for their shadow rays: the estimate is the
  // returned value plus shadows.visible_sum() over the terms filed during this call. May be
  // non-finite on numerically hopeless input; the caller discards such estimates.
  glm::dvec3 radiance(const PixelSample& sample, const Ray& camera_ray, const SurfaceHit* first_hit,
                      ShadowBatch& shadows, RenderCounters& counters) const;

  // Whether the camera ray's first hit emits toward the camera: an emissive triangle seen from
  // its emitting side or, for a ray that leaves the scene, a background that is not black. The
  // emitter mask's indicator (docs/job.md), whatever hide_emitters says.
  bool camera_sees_emitter(const Ray& camera_ray, const SurfaceHit* first_hit) const;

  const EmbreeScene& geometry() const { return geometry_; }

 private:
  // The part of a path after vertex 0 (the first hit), for branch `branch`.
  glm::dvec3 trace_branch(const PixelSample& sample, SurfaceHit hit, glm::vec3 wo, uint32_t branch,
                          ShadowBatch& shadows, RenderCounters& counters) const;
  // Light sampling at a Lambertian vertex, MIS-weighted against BSDF sampling: files the term,
  // times `throughput`, with its shadow segment.
  void direct_light(const PixelSample& sample, uint32_t dimension, const SurfaceHit& hit, const Material& material,
                    const glm::vec3& facing_normal, const glm::vec3& throughput, ShadowBatch& shadows,
                    RenderCounters& counters) const;
  float survival_probability(const Material& material, const glm::vec3& throughput) const;

  const SceneData& scene_;
  const EmbreeScene& geometry_;
  const Lights& lights_;
  const Sampler& sampler_;
  const IntegratorSettings settings_;
  const glm::vec3 background_;
  const int depth_cap_;  // max_depth, or the safety cap when unbounded
};

}  // namespace mcrt
