#pragma once
// Untrusted text made fit for a one-line message: at most a short prefix of it, valid UTF-8
// (invalid bytes become U+FFFD, so the JSON result line can always be written), control
// characters as spaces. A 200 MB URI or job value then costs one short line, not 200 MB.
#include <cstddef>
#include <string>
#include <string_view>

namespace mcrt {

inline constexpr size_t kQuotedPrefixBytes = 80;

// The length of the well-formed UTF-8 sequence starting at text[i], or 0 if it is not one
// (Unicode 15, table 3-7: no overlong forms, no surrogates, nothing above U+10FFFF; the JSON
// library refuses to write those).
inline size_t utf8_sequence_length(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char lead = byte(0);
  if (lead < 0x80) return 1;
  size_t length = 0;
  unsigned char second_min = 0x80, second_max = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) second_min = 0xA0;
    if (lead == 0xED) second_max = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) second_min = 0x90;
    if (lead == 0xF4) second_max = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size() || byte(1) < second_min || byte(1) > second_max) return 0;
  for (size_t k = 2; k < length; ++k) {
    if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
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
