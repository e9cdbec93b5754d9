#pragma once
// The memory a render will allocate, estimated before it allocates any of it, against what the
// machine (or the worker's container or rlimit) can still give: a job that cannot fit is
// refused with exit 2 instead of being killed by the OOM killer hours in, or thrashing a host
// shared with other workers.
#include <cstdint>
#include <optional>

#include "render/job.h"
#include "scene/scene_data.h"

namespace mcrt {

// Bytes still to be allocated by rendering `job` over the loaded `scene`: the film's per-pixel
// sums, the image and PNG made from it, the adaptive buffers, and Embree's copy and BVH of the
// triangles. An estimate from the data structures' sizes, within tens of percent.
uint64_t estimate_render_bytes(const Job& job, const SceneData& scene);

// The least of /proc/meminfo's MemAvailable, the cgroup v2 limit less its usage, and the
// address-space and data rlimits less what this process already uses; nullopt if none is known.
std::optional<uint64_t> available_memory_bytes();

// Throws InputError naming `resolution` with the estimate when it exceeds available_memory_bytes().
void require_memory_for(const Job& job, const SceneData& scene);

}  // namespace mcrt
