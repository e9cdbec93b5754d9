#pragma once
// The output paths of a job, checked before any rendering so that a render never destroys
// its own input or something that is not an image, and is never lost at the end because its
// target turns out unwritable.
#include <filesystem>
#include <vector>

#include "render/job.h"

namespace mcrt {

// Throws InputError naming `output.exr` or `output.png` when an output is the same file as
// the job's scene, its reference or any file the scene reads (`scene_files`), when EXR and PNG
// share one file (the second would replace the first), or when its target exists and is not a
// regular file: a directory, fifo or device node such as /dev/full, which the final rename
// would replace. Paths are compared after resolving symlinks (and hard links, when both exist).
void check_output_targets(const Job& job, const std::vector<std::filesystem::path>& scene_files);

}  // namespace mcrt
