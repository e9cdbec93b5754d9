#include "cmd/output_targets.h"

#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "util/input_error.h"
#include "util/printable.h"

namespace mcrt {
namespace {

namespace fs = std::filesystem;

struct NamedPath {
  std::string name;  // how the message names it: a key, or "a file the scene reads"
  fs::path path;
};

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code error;
  if (fs::exists(a, error) && fs::exists(b, error)) return fs::equivalent(a, b, error) && !error;
  const fs::path resolved_a = fs::weakly_canonical(fs::absolute(a), error);
  const fs::path resolved_b = fs::weakly_canonical(fs::absolute(b), error);
  return resolved_a == resolved_b;
}

std::string kind_of(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::fifo: return "a fifo";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

void require_regular_or_new(const NamedPath& output) {
  std::error_code error;
  const fs::file_status status = fs::status(output.path, error);  // follows symlinks
  if (status.type() == fs::file_type::not_found || status.type() == fs::file_type::regular) return;
  if (error) throw InputError(output.name, quoted_prefix(output.path.string()) + " cannot be examined: " + error.message());
  throw InputError(output.name, quoted_prefix(output.path.string()) + " is " + kind_of(status.type()) +
                                    "; expected a regular file or a new name in an existing folder");
}

}  // namespace

void check_output_targets(const Job& job, const std::vector<fs::path>& scene_files) {
  std::vector<NamedPath> outputs;
  if (job.output.exr) outputs.push_back({"output.exr", *job.output.exr});
  if (job.output.png) outputs.push_back({"output.png", *job.output.png});
  std::vector<NamedPath> inputs = {{"scene", job.scene}};
  if (job.reference) inputs.push_back({"reference", *job.reference});
  for (const fs::path& file : scene_files) inputs.push_back({"a file the scene reads", file});

  for (size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& output = outputs[i];
    require_regular_or_new(output);
    for (const NamedPath& input : inputs) {
      if (same_file(output.path, input.path)) {
        throw InputError(output.name, quoted_prefix(output.path.string()) + " is the same file as " + input.name +
                                          " " + quoted_prefix(input.path.string()) +
                                          ": the render would overwrite its own input; expected another path");
      }
    }
    for (size_t j = 0; j < i; ++j) {
      if (same_file(output.path, outputs[j].path)) {
        throw InputError(output.name, quoted_prefix(output.path.string()) + " is the same file as " +
                                          outputs[j].name + ": one image would replace the other; expected two paths");
      }
    }
  }
}

}  // namespace mcrt
