// Tests of printable_prefix / quoted_prefix: short, whole characters, always well-formed UTF-8.
#include "util/printable.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace mcrt {
namespace {

TEST(PrintablePrefix, ShortTextIsKeptWhole) {
  EXPECT_EQ(printable_prefix("uri.bin", 80), "uri.bin");
  EXPECT_EQ(quoted_prefix("a\"b"), "\"a\"b\"");
}

TEST(PrintablePrefix, LongTextIsCutAtACharacterWithAMark) {
  const std::string text = "ab\xC3\xA9" "cd";  // "abécd": é is two bytes
  EXPECT_EQ(printable_prefix(text, 3), "ab\xE2\x80\xA6");  // not half of é
  EXPECT_EQ(printable_prefix(text, 4), "ab\xC3\xA9\xE2\x80\xA6");
  EXPECT_EQ(printable_prefix(std::string(1 << 20, 'x'), 80).size(), 80u + 3u);
}

TEST(PrintablePrefix, IllFormedBytesAndControlsAreReplaced) {
  // Overlong NUL, a lone continuation byte, a surrogate, beyond U+10FFFF, a truncated sequence.
  for (const std::string bad : {"\xC0\x80", "\x80", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82"}) {
    const std::string shown = printable_prefix("a" + bad + "b", 80);
    EXPECT_NO_THROW(static_cast<void>(nlohmann::json(shown).dump())) << shown;
    EXPECT_EQ(shown.front(), 'a');
    EXPECT_EQ(shown.back(), 'b');
  }
  EXPECT_EQ(printable_prefix("line\nbreak\x01", 80), "line break ");
  EXPECT_EQ(printable_prefix("\xF0\x9F\x98\x80", 80), "\xF0\x9F\x98\x80");  // an emoji is fine
}

}  // namespace
}  // namespace mcrt
