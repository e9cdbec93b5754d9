// Job validation: every class of bad input is refused before rendering, naming the key path.
#include <gtest/gtest.h>

#include "render/job.h"
#include "util/input_error.h"

namespace mcrt {
namespace {

const char* kScene = "configs/scenes/cornell-box.gltf";

// The InputError's key path for `job`, or "" if it parses.
std::string rejected_at(const nlohmann::json& job) {
  try {
    parse_job(job);
  } catch (const InputError& error) {
    return error.where();
  }
  return "";
}

nlohmann::json with(const std::string& key, const nlohmann::json& value) {
  nlohmann::json job = {{"scene", kScene}};
  job[key] = value;
  return job;
}

TEST(ParseJob, DefaultsAreFilledAndHashed) {
  const Job job = parse_job({{"scene", kScene}});
  EXPECT_EQ(job.spp, 16u);
  EXPECT_EQ(job.width, 256u);
  EXPECT_EQ(job.integrator.max_depth, 5);
  EXPECT_TRUE(job.integrator.nee);
  EXPECT_EQ(job.integrator.roulette.mode, RouletteMode::throughput);
  EXPECT_EQ(job.canonical["sampler"]["type"], "independent");
  EXPECT_EQ(job.hash.size(), 16u);
}

TEST(ParseJob, HashIgnoresThreadsAndOutputsButNotTheImage) {
  const std::string base = parse_job({{"scene", kScene}}).hash;
  EXPECT_EQ(parse_job({{"scene", kScene}, {"threads", 2}, {"output", {{"exr", "x.exr"}}}}).hash, base);
  EXPECT_NE(parse_job({{"scene", kScene}, {"seed", 1}}).hash, base);
  EXPECT_NE(parse_job({{"scene", kScene}, {"integrator", {{"roulette", {{"p", 0.5}}}}}}).hash, base);
  // Explicit defaults are the same job.
  EXPECT_EQ(parse_job({{"scene", kScene}, {"spp", 16}}).hash, base);
  EXPECT_EQ(parse_job({{"scene", kScene}, {"integrator", {{"hide_emitters", false}}}}).hash, base);
  const Job hidden = parse_job({{"scene", kScene}, {"integrator", {{"hide_emitters", true}}}});
  EXPECT_TRUE(hidden.integrator.hide_emitters);
  EXPECT_NE(hidden.hash, base);
}

TEST(ParseJob, SamplerDefaultsAreFilledSoOneRenderHasOneCanonicalForm) {
  const Job implicit = parse_job(with("sampler", {{"type", "sobol"}}));
  const Job explicit_owen = parse_job(with("sampler", {{"type", "sobol"}, {"randomize", "owen"}}));
  EXPECT_EQ(implicit.canonical, explicit_owen.canonical);
  EXPECT_EQ(implicit.hash, explicit_owen.hash);
  EXPECT_EQ(implicit.canonical["sampler"]["randomize"], "owen");
  EXPECT_NE(parse_job(with("sampler", {{"type", "sobol"}, {"randomize", "none"}})).hash, implicit.hash);
  EXPECT_EQ(parse_job(with("sampler", {{"type", "halton"}})).canonical["sampler"]["randomize"], "owen");
  // The canonical form is a fixed point: parsing it again gives it back.
  EXPECT_EQ(parse_job(implicit.canonical).canonical, implicit.canonical);
}

TEST(ParseJob, RejectsBadInputNamingTheKey) {
  EXPECT_EQ(rejected_at({{"spp", 4}}), "scene");
  EXPECT_EQ(rejected_at(with("bogus", 1)), "bogus");
  EXPECT_EQ(rejected_at(with("", 1)), "\"\"");  // found by the fuzzer: the path was empty
  EXPECT_EQ(rejected_at(with("integrator", {{"", 1}})), "integrator.\"\"");
  EXPECT_EQ(rejected_at(with("spp", 0)), "spp");
  EXPECT_EQ(rejected_at(with("spp", "many")), "spp");
  EXPECT_EQ(rejected_at(with("spp", 1.5)), "spp");
  EXPECT_EQ(rejected_at(with("resolution", {0, 16})), "resolution[0]");
  EXPECT_EQ(rejected_at(with("resolution", {16})), "resolution");
  EXPECT_EQ(rejected_at(with("scene", "no/such/scene.gltf")), "scene");
  EXPECT_EQ(rejected_at(with("reference", "no/such/ref.exr")), "reference");
  EXPECT_EQ(rejected_at(with("integrator", {{"roulette", {{"p", 0.0}}}})), "integrator.roulette.p");
  EXPECT_EQ(rejected_at(with("integrator", {{"roulette", {{"p", 1.5}}}})), "integrator.roulette.p");
  EXPECT_EQ(rejected_at(with("integrator", {{"roulette", {{"mode", "sometimes"}}}})), "integrator.roulette.mode");
  EXPECT_EQ(rejected_at(with("integrator", {{"max_depth", -2}})), "integrator.max_depth");
  EXPECT_EQ(rejected_at(with("integrator", {{"branching", 0}})), "integrator.branching");
  EXPECT_EQ(rejected_at(with("integrator", {{"hemisphere", "sphere"}})), "integrator.hemisphere");
  EXPECT_EQ(rejected_at(with("integrator", {{"nee", 1}})), "integrator.nee");
  EXPECT_EQ(rejected_at(with("integrator", {{"hide_emitters", "yes"}})), "integrator.hide_emitters");
  EXPECT_EQ(rejected_at(with("integrator", {{"typo", 1}})), "integrator.typo");
  EXPECT_EQ(rejected_at(with("background", {1, -1, 1})), "background[1]");
  EXPECT_EQ(rejected_at(with("output", {{"exr", "no/such/dir/x.exr"}})), "output.exr");
  EXPECT_EQ(rejected_at(with("adaptive", {{"pilot_spp", 16}})), "adaptive.pilot_spp");
  EXPECT_EQ(rejected_at(with("adaptive", {{"rounds", 0}})), "adaptive.rounds");
  EXPECT_EQ(rejected_at(with("adaptive", {{"rounds", 17}})), "adaptive.rounds");
  EXPECT_EQ(rejected_at(with("adaptive", {{"uniform_share", 1.5}})), "adaptive.uniform_share");
  EXPECT_EQ(rejected_at(with("adaptive", {{"uniform_share", "half"}})), "adaptive.uniform_share");
  EXPECT_EQ(rejected_at(with("sampler", {{"type", "magic"}})), "sampler.type");
  EXPECT_EQ(rejected_at(nlohmann::json::array()), "job");
}

}  // namespace
}  // namespace mcrt
