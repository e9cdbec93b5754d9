#include "scene/scene_folder.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <system_error>

#include "util/printable.h"

namespace mcrt {
namespace {

namespace fs = std::filesystem;

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

// RFC 3986, 3.1: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" (before any '/').
std::string_view scheme_of(std::string_view uri) {
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return {};
  for (size_t i = 1; i < uri.size(); ++i) {
    const auto c = static_cast<unsigned char>(uri[i]);
    if (c == ':') return uri.substr(0, i);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return {};
  }
  return {};
}

bool is_data_scheme(std::string_view scheme) {
  return scheme.size() == 4 && std::equal(scheme.begin(), scheme.end(), "data", [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) == b;
         });
}

fs::path canonical_folder(const fs::path& folder) {
  const fs::path absolute = fs::absolute(folder.empty() ? fs::path(".") : folder);
  std::error_code error;
  fs::path canonical = fs::canonical(absolute, error);
  return error ? absolute.lexically_normal() : canonical;  // a missing folder: nothing resolves in it
}

}  // namespace

bool is_buffer_data_uri(std::string_view uri) {
  return starts_with(uri, "data:application/octet-stream;base64,") ||
         starts_with(uri, "data:application/gltf-buffer;base64,");
}

SceneFolder::SceneFolder(const fs::path& folder) : folder_(canonical_folder(folder)) {}

fs::path SceneFolder::resolve(std::string_view uri) const {
  const std::string where = "uri " + quoted_prefix(uri);
  const std::string_view scheme = scheme_of(uri);
  if (is_data_scheme(scheme)) {
    throw InputError(where, "an unsupported data: URI; expected data:application/octet-stream;base64,… or "
                            "data:application/gltf-buffer;base64,… (images: data:image/png;base64,… and the like)");
  }
  if (!scheme.empty()) throw InputError(where, "a URI scheme; expected a path relative to the scene's folder");
  if (uri.empty() || uri.find('\0') != std::string_view::npos) {
    throw InputError(where, "expected a non-empty path relative to the scene's folder");
  }
  if (uri.front() == '/') throw InputError(where, "an absolute path; expected a path relative to the scene's folder");
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(folder_ / fs::path(uri), error);
  if (error || !is_inside(resolved)) {
    throw InputError(where, "resolves outside the scene's folder (after symlinks); expected a file inside it");
  }
  if (!fs::is_regular_file(resolved, error)) throw InputError(where, "no such file in the scene's folder");
  return resolved;
}

void SceneFolder::expect_at_most(std::string_view uri, uintmax_t bytes) {
  try {
    size_limits_[resolve(uri)] = {std::string(uri), std::min(bytes, kMaxFileBytes)};
  } catch (const InputError&) {
    // Refused or missing: the parse reports it through expand().
  }
}

bool SceneFolder::is_inside(const fs::path& canonical) const {
  const auto [in_folder, in_path] = std::mismatch(folder_.begin(), folder_.end(), canonical.begin(), canonical.end());
  return in_folder == folder_.end() && in_path != canonical.end();
}

tinygltf::FsCallbacks SceneFolder::callbacks() {
  tinygltf::FsCallbacks callbacks{};
  callbacks.FileExists = &SceneFolder::exists;
  callbacks.ExpandFilePath = &SceneFolder::expand;
  callbacks.ReadWholeFile = &SceneFolder::read;
  callbacks.WriteWholeFile = &SceneFolder::write;
  callbacks.user_data = this;
  return callbacks;
}

// tinygltf asks for JoinPath(base_dir(), uri), then for "./" + uri (the working directory).
// Only the first is answered: with the canonical file, or "" (found nowhere) when refused.
std::string SceneFolder::expand(const std::string& joined, void* self) {
  auto& folder = *static_cast<SceneFolder*>(self);
  std::string prefix = folder.base_dir();
  if (prefix.empty() || prefix.back() != '/') prefix += '/';
  if (!starts_with(joined, prefix)) return {};
  try {
    return folder.resolve(std::string_view(joined).substr(prefix.size())).string();
  } catch (const InputError& refused) {
    if (!folder.refusal_) folder.refusal_ = refused;
    return {};
  }
}

bool SceneFolder::exists(const std::string& path, void*) {
  std::error_code error;
  return !path.empty() && fs::is_regular_file(path, error);
}

bool SceneFolder::read(std::vector<unsigned char>* out, std::string* error, const std::string& path, void* self) {
  auto& folder = *static_cast<SceneFolder*>(self);
  // Only what expand() returned: canonical paths inside the folder.
  if (path.empty() || !folder.is_inside(fs::path(path))) {
    *error = "outside the scene's folder";
    return false;
  }
  std::error_code size_error;
  const uintmax_t size = fs::file_size(path, size_error);
  const auto limit = folder.size_limits_.find(fs::path(path));
  const uintmax_t allowed = limit == folder.size_limits_.end() ? kMaxFileBytes : limit->second.second;
  if (!size_error && size > allowed) {
    const std::string uri = limit == folder.size_limits_.end() ? fs::path(path).filename().string() : limit->second.first;
    const std::string what = std::to_string(size) + " bytes, more than " +
                             (limit == folder.size_limits_.end() ? "the 2 GiB a scene file may have"
                                                                 : "its buffer's byteLength and 3 bytes of padding (" +
                                                                       std::to_string(allowed) + ")");
    if (!folder.refusal_) folder.refusal_ = InputError("uri " + quoted_prefix(uri), what + "; refused before reading");
    *error = "too large";
    return false;
  }
  std::ifstream file(path, std::ios::binary);
  if (file) out->assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  if (!file.is_open() || file.bad()) {
    *error = "cannot be read";
    return false;
  }
  folder.files_read_.push_back(path);
  return true;
}

bool SceneFolder::write(std::string* error, const std::string&, const std::vector<unsigned char>&, void*) {
  *error = "the scene loader writes no files";
  return false;
}

}  // namespace mcrt
