// Tests of json_nesting_depth: brackets count only outside strings, escapes included.
#include "util/json_depth.h"

#include <string>

#include <gtest/gtest.h>

namespace mcrt {
namespace {

TEST(JsonNestingDepth, CountsArraysAndObjects) {
  EXPECT_EQ(json_nesting_depth("1"), 0u);
  EXPECT_EQ(json_nesting_depth("{\"a\": [1, {\"b\": []}]}"), 4u);
  EXPECT_EQ(json_nesting_depth(std::string(100000, '[') + std::string(100000, ']')), 100000u);
}

TEST(JsonNestingDepth, IgnoresBracketsInStringsAndEscapedQuotes) {
  EXPECT_EQ(json_nesting_depth("{\"a\": \"[[[[{{{{\"}"), 1u);
  EXPECT_EQ(json_nesting_depth("[\"\\\"[[[\", \"\\\\\", [1]]"), 2u);
}

TEST(JsonNestingDepth, RefusesBeyondTheLimitNamingIt) {
  EXPECT_NO_THROW(require_nesting_at_most(std::string(64, '[') + std::string(64, ']'), 64, "job.json"));
  try {
    require_nesting_at_most(std::string(65, '['), 64, "job.json");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), "job.json");
    EXPECT_STREQ(error.what(), "job.json: nested 65 levels deep, expected at most 64");
  }
}

}  // namespace
}  // namespace mcrt
