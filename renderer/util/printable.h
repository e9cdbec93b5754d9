#pragma once
// Untrusted text made fit for a one-line message: at most a short prefix of it, valid UTF-8
// (invalid bytes become U+FFFD, so the JSON result line can always be written), control
// characters as spaces. A 200 MB URI or job value then costs one short line, not 200 MB.
#include <cstddef>
#include <string>
#include <string_view>

namespace mcrt {

inline constexpr size_t kQuotedPrefixBytes = 80;

// The length of the valid UTF-8 sequence starting at text[i], or 0 if it is not one.
inline size_t utf8_sequence_length(std::string_view text, size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  const size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || i + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  }
  return length;
}

// At most `max_bytes` of `text` (whole characters), "…" marking a cut.
inline std::string printable_prefix(std::string_view text, size_t max_bytes) {
  std::string shown;
  size_t i = 0;
  while (i < text.size()) {
    const size_t length = utf8_sequence_length(text, i);
    const std::string_view replacement = length == 0 ? "\xEF\xBF\xBD" : text.substr(i, length);
    if (shown.size() + replacement.size() > max_bytes) break;
    if (length == 1 && static_cast<unsigned char>(text[i]) < 0x20) {
      shown += ' ';
    } else {
      shown += replacement;
    }
    i += length == 0 ? 1 : length;
  }
  if (i < text.size()) shown += "\xE2\x80\xA6";  // …
  return shown;
}

// The same in double quotes, for naming a piece of input: `uri "../../etc/pas…"`.
inline std::string quoted_prefix(std::string_view text, size_t max_bytes = kQuotedPrefixBytes) {
  return "\"" + printable_prefix(text, max_bytes) + "\"";
}

}  // namespace mcrt
