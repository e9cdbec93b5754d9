#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "samplers/sampler.h"
#include "util/input_error.h"

namespace mcrt {
namespace {

// The `where` of the InputError make_sampler throws for `spec`, or "" if it accepts it.
std::string rejected_key(const std::string& spec) {
  try {
    make_sampler(nlohmann::json::parse(spec), "sampler", 16, 0);
  } catch (const InputError& error) {
    return error.where();
  }
  return "";
}

TEST(MakeSampler, AcceptsEveryTypeAndRandomization) {
  for (const char* spec :
       {R"({})", R"({"type": "independent"})", R"({"type": "stratified"})", R"({"type": "multijitter"})",
        R"({"type": "latin-hypercube"})", R"({"type": "halton", "randomize": "none"})",
        R"({"type": "halton", "randomize": "permute-digits"})",
        R"({"type": "hammersley", "randomize": "owen"})", R"({"type": "sobol"})",
        R"({"type": "sobol", "randomize": "xor-shift"})", R"({"type": "zsobol"})",
        R"({"type": "padded-sobol"})"}) {
    EXPECT_EQ(rejected_key(spec), "") << spec;
  }
}

TEST(MakeSampler, RejectsBadSpecsNamingTheKey) {
  EXPECT_EQ(rejected_key(R"("sobol")"), "sampler");
  EXPECT_EQ(rejected_key(R"({"type": "sobel"})"), "sampler.type");
  EXPECT_EQ(rejected_key(R"({"type": 3})"), "sampler.type");
  EXPECT_EQ(rejected_key(R"({"type": "sobol", "randomize": "permute-digits"})"), "sampler.randomize");
  EXPECT_EQ(rejected_key(R"({"type": "halton", "randomize": "xor-shift"})"), "sampler.randomize");
  EXPECT_EQ(rejected_key(R"({"type": "halton", "randomize": true})"), "sampler.randomize");
  EXPECT_EQ(rejected_key(R"({"type": "stratified", "randomize": "owen"})"), "sampler.randomize");
  EXPECT_EQ(rejected_key(R"({"type": "sobol", "scramble": "owen"})"), "sampler.scramble");
}

TEST(MakeSampler, MessageSaysWhatIsExpected) {
  try {
    make_sampler(nlohmann::json::parse(R"({"type": "sobol", "randomize": "x"})"), "job.sampler", 4, 0);
    FAIL() << "accepted a bad randomize";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), "job.sampler.randomize");
    EXPECT_NE(std::string(error.what()).find("\"xor-shift\""), std::string::npos) << error.what();
  }
}

TEST(MakeSampler, RejectsZeroSamplesPerPixel) {
  EXPECT_THROW(make_sampler(nlohmann::json::object(), "sampler", 0, 0), InputError);
}

}  // namespace
}  // namespace mcrt
