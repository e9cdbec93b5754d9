#pragma once
// Nesting depth of JSON text, measured before parsing: the JSON libraries here (nlohmann's,
// also inside tinygltf) build and walk values recursively, so a file nested 100,000 arrays deep
// overflows the call stack (SIGSEGV) however small it is. One pass counting [ { ] } outside
// strings; it does not validate the JSON, the parser does that afterwards.
#include <cstddef>
#include <string>
#include <string_view>

#include "util/input_error.h"

namespace mcrt {

inline constexpr size_t kMaxJobNesting = 64;     // a job is at most 4 deep (sampler specs ~3 more)
inline constexpr size_t kMaxGltfNesting = 128;   // glTF itself needs ~6; extras get the rest

inline size_t json_nesting_depth(std::string_view text) {
  size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// Throws InputError(where, ...) if `text` nests deeper than `limit`.
inline void require_nesting_at_most(std::string_view text, size_t limit, const std::string& where) {
  const size_t depth = json_nesting_depth(text);
  if (depth > limit) {
    throw InputError(where, "nested " + std::to_string(depth) + " levels deep, expected at most " +
                                std::to_string(limit));
  }
}

}  // namespace mcrt
