#include "cmd/memory_budget.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

#include "util/input_error.h"

namespace mcrt {
namespace {

// Per pixel: the film's sums (3 + 3 doubles and a count, image/film.h), the float image
// (3 channels, 7 with AOVs), the 8-bit PNG, and during adaptive rounds the priorities,
// shares and sample counts of render/adaptive.cpp and render_image.cpp. Measured peak RSS
// over 1024x1024 pixels (cornell-box.gltf, /usr/bin/time): 68.6 B/pixel, 85 with AOVs,
// 115 adaptive; the estimate gives 68, 84 and 148.
constexpr uint64_t kFilmBytesPerPixel = 56;
constexpr uint64_t kAdaptiveBytesPerPixel = 80;
// Per triangle: Embree's vertex and index copies and its high-quality BVH with build scratch,
// and the renderer's own triangle record. heavy-1m.glb (1 M triangles) peaks at 227 MB in
// all, loading included: 256 B/triangle covers what is allocated after loading.
constexpr uint64_t kBytesPerTriangle = 256;

std::optional<uint64_t> read_number(const char* path) {
  std::ifstream file(path);
  unsigned long long value = 0;
  if (file >> value) return value;
  return std::nullopt;  // absent, or "max" for no cgroup limit
}

std::optional<uint64_t> meminfo_kib(const std::string& field) {
  std::ifstream meminfo("/proc/meminfo");
  std::string name;
  unsigned long long kib = 0;
  std::string unit;
  while (meminfo >> name >> kib >> unit) {
    if (name == field + ":") return kib;
  }
  return std::nullopt;
}

// This process's current virtual size and data segment, from /proc/self/status (kB).
std::optional<uint64_t> self_status_kib(const std::string& field) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind(field + ":", 0) == 0) return std::stoull(line.substr(field.size() + 1));
  }
  return std::nullopt;
}

void limit_to(std::optional<uint64_t>& least, uint64_t bytes) { least = least ? std::min(*least, bytes) : bytes; }

void limit_by_rlimit(std::optional<uint64_t>& least, int resource, const std::string& used_field) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return;
  const uint64_t used = self_status_kib(used_field).value_or(0) * 1024;
  limit_to(least, limit.rlim_cur > used ? limit.rlim_cur - used : 0);
}

std::string gib(uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GiB", double(bytes) / (1024.0 * 1024.0 * 1024.0));
  return text;
}

}  // namespace

uint64_t estimate_render_bytes(const Job& job, const SceneData& scene) {
  const uint64_t pixels = uint64_t(job.width) * job.height;
  uint64_t per_pixel = kFilmBytesPerPixel + sizeof(float) * (job.output.aovs ? 7 : 3);
  if (job.output.png) per_pixel += 3;
  if (job.adaptive) per_pixel += kAdaptiveBytesPerPixel;
  return pixels * per_pixel + uint64_t(scene.triangles.size()) * kBytesPerTriangle;
}

std::optional<uint64_t> available_memory_bytes() {
  std::optional<uint64_t> least;
  if (const auto kib = meminfo_kib("MemAvailable")) limit_to(least, *kib * 1024);
  const auto cgroup_max = read_number("/sys/fs/cgroup/memory.max");
  if (cgroup_max) {
    const uint64_t used = read_number("/sys/fs/cgroup/memory.current").value_or(0);
    limit_to(least, *cgroup_max > used ? *cgroup_max - used : 0);
  }
  limit_by_rlimit(least, RLIMIT_AS, "VmSize");
  limit_by_rlimit(least, RLIMIT_DATA, "VmData");
  return least;
}

void require_memory_for(const Job& job, const SceneData& scene) {
  const uint64_t needed = estimate_render_bytes(job, scene);
  const std::optional<uint64_t> available = available_memory_bytes();
  if (!available || needed <= *available) return;
  throw InputError("resolution", "rendering " + std::to_string(job.width) + "x" + std::to_string(job.height) +
                                     " needs about " + gib(needed) + " but only " + gib(*available) +
                                     " of memory is available; expected a smaller resolution (or more memory)");
}

}  // namespace mcrt
