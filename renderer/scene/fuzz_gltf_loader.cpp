// libFuzzer harness for the glTF loader: any bytes must load or throw InputError, never crash,
// leak or hit undefined behaviour (built with ASan/UBSan, see CMakeLists.txt), and a scene
// that loads has read no file outside its folder. Run from the repository root: the folder is
// configs/scenes, whose real files fuzzed URIs may name (and whose parents they may try).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "scene/gltf_loader.h"
#include "util/input_error.h"

namespace {

const std::filesystem::path kFolder = "configs/scenes";

bool inside_folder(const std::filesystem::path& file) {
  static const std::filesystem::path folder = std::filesystem::canonical(kFolder);
  const auto [in_folder, in_file] = std::mismatch(folder.begin(), folder.end(), file.begin(), file.end());
  return in_folder == folder.end() && in_file != file.end();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const mcrt::SceneData scene =
        mcrt::load_scene_from_memory(std::string_view(reinterpret_cast<const char*>(data), size), kFolder);
    for (const std::filesystem::path& file : scene.files_read) {
      if (!inside_folder(file)) __builtin_trap();
    }
  } catch (const mcrt::InputError&) {
  }
  return 0;
}
