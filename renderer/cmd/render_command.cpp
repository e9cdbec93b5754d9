#include "cmd/render_command.h"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include "cmd/memory_budget.h"
#include "cmd/output_targets.h"
#include "cmd/result_line.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "mcrt_version.h"
#include "render/job.h"
#include "render/renderer.h"
#include "scene/float_range.h"
#include "scene/gltf_loader.h"

namespace mcrt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Everything that can be checked before rendering: the job, the scene, the camera, the reference.
struct PreparedJob {
  Job job;
  SceneData scene;
  std::optional<Image> reference;
  double load_seconds = 0.0;
};

PreparedJob prepare(const std::string& source) {
  const Clock::time_point start = Clock::now();
  PreparedJob prepared{parse_job(read_job_json(source)), {}, {}, 0.0};
  const Job& job = prepared.job;
  prepared.scene = load_scene(job.scene);
  if (job.camera >= prepared.scene.cameras.size())
    throw InputError("camera", "expected an index below the scene's camera count (" +
                                   std::to_string(prepared.scene.cameras.size()) + "), got " +
                                   std::to_string(job.camera));
  if (job.reference) {
    prepared.reference = read_exr(*job.reference);
    if (prepared.reference->width != int(job.width) || prepared.reference->height != int(job.height))
      throw InputError("reference", "expected an image of the job's resolution " + std::to_string(job.width) + "x" +
                                        std::to_string(job.height) + ", got " +
                                        std::to_string(prepared.reference->width) + "x" +
                                        std::to_string(prepared.reference->height));
  }
  check_output_targets(job, prepared.scene.files_read);
  require_memory_for(job, prepared.scene);
  scale_to_unit_extent(prepared.scene);  // exact, image unchanged (scene/float_range.h)
  prepared.load_seconds = seconds_since(start);
  return prepared;
}

// The loader's warnings, and one for a scene without an emitter: not an error (the background
// may light it), but under a black one every image is black; the runner refuses that unless
// the study allows it (docs/config.md).
std::vector<std::string> scene_warnings(const SceneData& scene) {
  std::vector<std::string> warnings = scene.warnings;
  const bool lit = std::any_of(scene.triangle_material.begin(), scene.triangle_material.end(),
                               [&](uint32_t m) { return scene.materials[m].is_emissive(); });
  if (!lit) warnings.push_back("no emitter: no triangle has an emissive material");
  return warnings;
}

nlohmann::json path_or_null(const std::optional<std::filesystem::path>& path) {
  return path ? nlohmann::json(path->string()) : nlohmann::json();
}

}  // namespace

int render_command(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::cerr << "usage: mcrt-render render JOB.json   (or - for stdin)\n";
    return 2;
  }
  return run_reporting_errors([&] {
    const Clock::time_point start = Clock::now();
    const PreparedJob prepared = prepare(args[0]);  // every input check, before any rendering
    const Job& job = prepared.job;
    Renderer renderer(job, prepared.scene);
    std::vector<std::string> warnings = scene_warnings(prepared.scene);
    warnings.insert(warnings.end(), renderer.lights().warnings().begin(), renderer.lights().warnings().end());
    for (const std::string& warning : warnings) std::cerr << "mcrt-render: warning: " << warning << "\n";
    const unsigned threads = job.threads ? job.threads : std::max(1u, std::thread::hardware_concurrency());
    const Clock::time_point render_start = Clock::now();
    RenderCounters counters;
    const Film film = renderer.render(threads, counters);
    const double render_seconds = seconds_since(render_start);

    const Image image = film.to_image(job.output.aovs);
    if (job.output.exr) write_exr(*job.output.exr, image);
    if (job.output.png) write_png_srgb(*job.output.png, image);

    nlohmann::json result = {
        {"status", "ok"},
        {"renderer_version", kRendererVersion},
        {"job_hash", job.hash},
        {"width", job.width},
        {"height", job.height},
        {"spp", job.spp},
        {"threads", threads},
        {"timings",
         {{"load_s", prepared.load_seconds},
          {"bvh_s", renderer.geometry().build_seconds()},
          {"render_s", render_seconds},
          {"total_s", seconds_since(start)}}},
        {"counts", to_json(counters)},
        {"mrays_per_s", double(counters.rays()) / render_seconds * 1e-6},
        {"paths_per_s", double(counters.camera_paths) / render_seconds},
        {"outputs", {{"exr", path_or_null(job.output.exr)}, {"png", path_or_null(job.output.png)}}},
        {"warnings", warnings},
    };
    if (prepared.reference) result["metrics"] = to_json(compare_images(image, *prepared.reference));
    std::cout << result.dump() << std::endl;
    return 0;
  });
}

}  // namespace mcrt
