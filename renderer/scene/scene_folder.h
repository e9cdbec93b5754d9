#pragma once
// What a scene may read: the one rule for every external URI of a glTF file, buffers and
// images, .gltf and .glb alike. A URI names a file only as a relative path that, after
// normalization and symlink resolution, is a regular file inside the scene file's folder.
// `data:` URIs are decoded in memory, and only in the base64 forms glTF defines; any other
// `data:` form, scheme or absolute path is refused, never opened. tinygltf opens files only
// through the callbacks below, so it can open nothing else (it would also try the working
// directory, which the callbacks refuse). Refusals quote a short prefix of the URI and say
// nothing about files outside the folder (neither whether they exist nor their size).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

#include "util/input_error.h"

namespace mcrt {

// A buffer's data: URI as the glTF 2.0 spec (5.10, buffer.uri) allows it, decoded in memory.
bool is_buffer_data_uri(std::string_view uri);

class SceneFolder {
 public:
  // `folder` need not be canonical; it must exist.
  explicit SceneFolder(const std::filesystem::path& folder);

  // The canonical path of the file `uri` names, or InputError naming the URI.
  std::filesystem::path resolve(std::string_view uri) const;

  // tinygltf file access confined to the folder: it may read only what resolve() accepts and
  // writes nothing. The callbacks point into this object, which must outlive the parser.
  tinygltf::FsCallbacks callbacks();
  // The folder as tinygltf's base directory: it joins "<base>/<uri>", the callbacks take the
  // URI back out of that.
  std::string base_dir() const { return folder_.string(); }

  // The most bytes a scene file, or any file it names, may have: a file is sized before it is
  // read, so a huge (or sparse) file is refused instead of exhausting memory. 2 GiB, half of
  // what tinygltf's 32-bit sizes hold; the heaviest shipped scene is 36 MB.
  static constexpr uintmax_t kMaxFileBytes = uintmax_t(1) << 31;
  // A buffer's file may be no longer than its byteLength and 3 bytes of padding (glTF 2.0
  // spec, 3.6.1.2): recorded before the parse, checked before the read.
  void expect_at_most(std::string_view uri, uintmax_t bytes);

  // The first URI refused during a parse (tinygltf turns it into "File not found", or for an
  // image only into a warning; the caller reports this instead).
  const std::optional<InputError>& refusal() const { return refusal_; }
  // Every file read, canonical, in the order read.
  const std::vector<std::filesystem::path>& files_read() const { return files_read_; }

 private:
  static std::string expand(const std::string& joined, void* self);
  static bool exists(const std::string& path, void* self);
  static bool read(std::vector<unsigned char>* out, std::string* error, const std::string& path, void* self);
  static bool write(std::string* error, const std::string&, const std::vector<unsigned char>&, void*);
  bool is_inside(const std::filesystem::path& canonical) const;

  std::filesystem::path folder_;
  std::map<std::filesystem::path, std::pair<std::string, uintmax_t>> size_limits_;  // canonical -> (uri, bytes)
  std::optional<InputError> refusal_;
  std::vector<std::filesystem::path> files_read_;
};

}  // namespace mcrt
