#pragma once
// One job's renderer, wired: the scene's BVH, its lights, the camera, the sampler and the path
// tracer. The render command and the benchmark both build exactly this.
#include <memory>

#include "image/film.h"
#include "render/camera.h"
#include "render/embree_scene.h"
#include "render/job.h"
#include "render/lights.h"
#include "render/path_tracer.h"
#include "render/render_counters.h"
#include "samplers/sampler.h"
#include "scene/scene_data.h"

namespace mcrt {

class Renderer {
 public:
  // `scene` must outlive the renderer; job.camera must index one of its cameras.
  Renderer(const Job& job, const SceneData& scene);

  // The whole image on `threads` threads; bit-identical whatever `threads` is.
  Film render(unsigned threads, RenderCounters& counters) const;

  EmbreeScene& geometry() { return geometry_; }
  const Lights& lights() const { return lights_; }

 private:
  const Job& job_;
  EmbreeScene geometry_;
  std::unique_ptr<Sampler> sampler_;
  Lights lights_;
  Camera camera_;
  PathTracer tracer_;
};

}  // namespace mcrt
