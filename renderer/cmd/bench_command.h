#pragma once
#include <string>
#include <vector>

namespace mcrt {

// `mcrt-render bench [--quick] [--spp N] [--repeats N] [--scene PATH]...`: renders each scene at
// 256x256 (max_depth 5, i.e. Mitsuba's max_depth 6; NEE; independent sampler) at 1 and 2
// threads and prints camera paths/s and rays/s; then traces the very same rays through bare
// Embree, each kind with its best query in a tight loop (cmd/embree_bound.h), and prints those
// rates, the paths/s they bound and the renderer's fraction of it. A benchmark: it prints, it
// asserts nothing.
int bench_command(const std::vector<std::string>& args);

}  // namespace mcrt
