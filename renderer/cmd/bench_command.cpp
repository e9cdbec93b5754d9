#include "cmd/bench_command.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include <sched.h>

#include "cmd/embree_bound.h"
#include "cmd/result_line.h"
#include "render/job.h"
#include "render/renderer.h"
#include "render/tiles.h"
#include "scene/float_range.h"
#include "scene/gltf_loader.h"

namespace mcrt {
namespace {

// 5 bounces: Mitsuba's max_depth 6 counts the camera segment too, so this is equal depth.
constexpr int kBenchDepth = 5;

struct BenchOptions {
  std::vector<std::string> scenes;
  uint32_t spp = 4;
  int repeats = 3;  // the median of these is reported: the machine is shared and noisy
  double bound_seconds = 0.2;  // of tracing per ray kind and query in each bound measurement
};

int positive_integer(const std::string& flag, const std::string& text) {
  int n = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (error != std::errc() || end != text.data() + text.size() || n < 1)
    throw InputError(flag, "expected an integer >= 1, got \"" + text + "\"");
  return n;
}

BenchOptions parse_options(const std::vector<std::string>& args) {
  BenchOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--quick") {
      options.spp = 1;
      options.repeats = 1;
      options.bound_seconds = 0.02;
    } else if ((a == "--spp" || a == "--scene" || a == "--repeats") && i + 1 < args.size()) {
      const std::string& v = args[++i];
      if (a == "--scene") {
        options.scenes.push_back(v);
        continue;
      }
      const int n = positive_integer(a, v);
      if (a == "--spp") options.spp = uint32_t(n);
      else options.repeats = n;
    } else {
      throw InputError(a, "unknown flag; expected --quick, --spp N, --repeats N or --scene PATH");
    }
  }
  if (options.scenes.empty()) {
    options.scenes.push_back("configs/scenes/cornell-box.gltf");
    if (std::filesystem::exists("configs/scenes/heavy-1m.glb")) options.scenes.push_back("configs/scenes/heavy-1m.glb");
  }
  return options;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename Work>
double seconds_of(Work&& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The CPU the 1-thread measurements run on: the last one this process may use, which on a VM
// is usually not the one taking the interrupts. -1 when the mask cannot be read.
int one_thread_cpu() {
  cpu_set_t mask;
  if (sched_getaffinity(0, sizeof(mask), &mask) != 0) return -1;
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu)
    if (CPU_ISSET(cpu, &mask)) return cpu;
  return -1;
}

// Runs `work` with the calling thread, and the threads it starts (they inherit the mask), on
// `cpu` alone, then restores the mask. The two vCPUs of a shared machine can differ by 10-15 %,
// so a 1-thread render and its bare replay that land on different ones skew their ratio.
template <typename Work>
void pinned_to(int cpu, Work&& work) {
  cpu_set_t saved, one;
  const bool pin = cpu >= 0 && sched_getaffinity(0, sizeof(saved), &saved) == 0;
  if (pin) {
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    sched_setaffinity(0, sizeof(one), &one);
  }
  work();
  if (pin) sched_setaffinity(0, sizeof(saved), &saved);
}

// Each kind's median over the repeats.
KindRates median_rates(const std::vector<KindRates>& rates) {
  auto median_of = [&](double KindRates::*rate) {
    std::vector<double> v;
    for (const KindRates& r : rates) v.push_back(r.*rate);
    return median(v);
  };
  return {median_of(&KindRates::camera_x16), median_of(&KindRates::bounce_x1), median_of(&KindRates::bounce_x16),
          median_of(&KindRates::shadow_x1), median_of(&KindRates::shadow_x16)};
}

// The rate columns in Mrays/s and the bound in paths/s, as the table prints them.
std::string rate_cells(const KindRates& rates, double bound_paths_per_s) {
  char cells[128];
  std::snprintf(cells, sizeof cells, "%12.2f %12.2f %12.2f %12.2f %12.2f %14.0f", rates.camera_x16 * 1e-6,
                rates.bounce_x1 * 1e-6, rates.bounce_x16 * 1e-6, rates.shadow_x1 * 1e-6, rates.shadow_x16 * 1e-6,
                bound_paths_per_s);
  return cells;
}

void bench_scene(const std::string& scene_path, const BenchOptions& options) {
  const Job job = parse_job({{"scene", scene_path},
                             {"resolution", {256, 256}},
                             {"spp", options.spp},
                             {"integrator", {{"max_depth", kBenchDepth}, {"nee", true}}}});
  SceneData scene = load_scene(job.scene);
  scale_to_unit_extent(scene);  // as the render command traces it
  Renderer renderer(job, scene);
  std::printf("\n%s: %zu triangles, 256x256, %u spp, max_depth %d, NEE, independent sampler\n", scene_path.c_str(),
              scene.triangles.size(), options.spp, kBenchDepth);

  // The ray mix, recorded once on one thread.
  std::vector<RecordedRay> rays;
  renderer.geometry().record_rays(&rays);
  RenderCounters recorded;
  renderer.render(1, recorded);
  renderer.geometry().record_rays(nullptr);
  const EmbreeBound bare(renderer.geometry().handle(), rays);

  std::printf("%-8s %12s %9s %12s %12s %12s %12s %12s %14s %9s\n", "threads", "paths/s", "Mrays/s", "camera x16",
              "bounce x1", "bounce x16", "shadow x1", "shadow x16", "bound paths/s", "fraction");
  for (unsigned threads : {1u, 2u}) {
    std::vector<double> render_times, fractions;
    std::vector<KindRates> rates;
    RenderCounters counters;
    pinned_to(threads == 1 ? one_thread_cpu() : -1, [&] {
      for (int r = 0; r < options.repeats; ++r) {
        counters = RenderCounters{};
        render_times.push_back(seconds_of([&] { renderer.render(threads, counters); }));
        // Bare Embree on the same rays, split over the same number of threads.
        rates.push_back(bare.measure(threads, options.bound_seconds));
        // Paired within a repeat, so that load on the shared machine drifting between repeats cancels.
        const double bound = bound_paths_per_second(rates.back(), bare.mix(), recorded.camera_paths);
        fractions.push_back(counters.camera_paths / render_times.back() / bound);
      }
    });
    const double render_s = median(render_times);
    // Each kind's median rate; the bound from those, what any renderer tracing this ray mix with
    // this Embree could reach if all else were free.
    const KindRates typical = median_rates(rates);
    std::printf("%-8u %12.0f %9.2f %s %8.0f%%\n", threads, counters.camera_paths / render_s,
                counters.rays() / render_s * 1e-6,
                rate_cells(typical, bound_paths_per_second(typical, bare.mix(), recorded.camera_paths)).c_str(),
                100.0 * median(fractions));
  }
  std::printf("ray mix: %llu camera, %llu bounce, %llu shadow rays per frame\n",
              (unsigned long long)recorded.camera_rays, (unsigned long long)recorded.bounce_rays,
              (unsigned long long)recorded.shadow_rays);
}

}  // namespace

int bench_command(const std::vector<std::string>& args) {
  return run_reporting_errors([&] {
    const BenchOptions options = parse_options(args);
    std::printf("mcrt-render bench: median of %d runs, %u hardware threads, 1-thread runs on CPU %d\n",
                options.repeats, std::thread::hardware_concurrency(), one_thread_cpu());
    for (const std::string& scene : options.scenes) bench_scene(scene, options);
    return 0;
  });
}

}  // namespace mcrt
