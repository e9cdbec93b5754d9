#include "render/renderer.h"

#include "render/render_image.h"

namespace mcrt {

Renderer::Renderer(const Job& job, const SceneData& scene)
    : job_(job),
      geometry_(scene),
      sampler_(make_sampler(job.sampler, "sampler", job.spp, job.seed)),
      lights_(scene, geometry_, job.integrator.light_sampling),
      camera_(scene.cameras.at(job.camera), int(job.width), int(job.height)),
      tracer_(scene, geometry_, lights_, *sampler_, job.integrator, glm::vec3(job.background)) {}

Film Renderer::render(unsigned threads, RenderCounters& counters) const {
  return render_image(job_, tracer_, *sampler_, camera_, threads, counters);
}

}  // namespace mcrt
