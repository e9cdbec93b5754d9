// The configuration matrix: every job key, and every value of every key that has a list of
// values, rendered small against an answer known without the renderer's help, with the result
// line's ray counters checked where the key changes the work and not the mean.
//
// The answers:
// - enclosure: inside the closed sphere of albedo a = 0.5 whose walls emit Le = 1, a path of
//   max_depth d bounces carries L = Le (1 - a^(d+1)) / (1 - a) (minus Le with hide_emitters),
//   every pixel alike. Each row's image mean is compared with it.
// - furnace: the white furnace's sphere of albedo 0.8 under a constant background b reflects
//   exactly 0.8 b (the centre pixels, all on the sphere).
// - same image: keys that must not change the image (threads, outputs, reference) give a film
//   identical bit for bit to the base job's, and the same job hash.
// - same as a checked configuration: the row's image against the same scene rendered by a
//   configuration already checked (BSDF sampling alone, branching 1), block by block.
// - crop of a square: a 2:1 or 1:2 image against the matching columns of a square image of the
//   same height (the vertical field of view is the file's, so the pixels coincide).
//
// The rows must cover the job schema: the test `EveryKeyAndValueOfTheSchemaHasARow` walks the
// canonical job (every key with its default) and asks the parser for each key's list of values,
// so a key or value added to render/job.cpp or make_sampler.cpp without a row here fails.
//
// Tolerances: a single mean within kSigmas = 4 standard errors; block comparisons, 16 or more
// per image, within kBlockSigmas = 4.5 each (Bonferroni: under 1e-3 false alarms per image);
// counters of random events (roulette) within kSigmas of their binomial standard deviation,
// exact where no randomness decides them. Seeds are fixed, so every run gives the same verdict.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "render/render_test_support.h"
#include "samplers/sampler.h"
#include "util/input_error.h"

namespace mcrt {
namespace {

using nlohmann::json;
using testing::image_mean;
using testing::region_mean;
using testing::render_job;

constexpr double kSigmas = 4.0;
constexpr double kBlockSigmas = 4.5;
constexpr double kAlbedo = 0.5;  // of closed-sphere-albedo-0.5.gltf, whose walls emit Le = 1

enum class Answer { enclosure, furnace, same_image, same_as_checked, crop_of_square };

struct Row {
  std::string name;
  Answer answer;
  json patch;                 // merged into the answer's base job (RFC 7386 merge patch)
  json checked_patch = {};    // same_as_checked: the configuration already checked
};

json base_job(Answer answer) {
  switch (answer) {
    case Answer::enclosure:
    case Answer::same_image:
      return {{"scene", "configs/scenes/closed-sphere-albedo-0.5.gltf"},
              {"resolution", {8, 8}},
              {"spp", 64},
              {"seed", 7},
              {"integrator", {{"max_depth", 3}}}};
    case Answer::furnace:
      return {{"scene", "configs/scenes/furnace.gltf"}, {"resolution", {24, 24}}, {"spp", 16},
              {"background", {0.5, 0.5, 0.5}}};
    case Answer::same_as_checked:
      return {{"scene", "configs/scenes/cornell-spheres.gltf"},
              {"resolution", {16, 16}},
              {"spp", 256},
              {"seed", 3},
              {"integrator", {{"max_depth", 4}, {"roulette", {{"mode", "off"}}}}}};
    case Answer::crop_of_square:
      return {{"scene", "configs/scenes/cornell-box.gltf"}, {"spp", 64}, {"seed", 5},
              {"integrator", {{"max_depth", 3}}}};
  }
  return {};
}

json patched(json job, const json& patch) {
  job.merge_patch(patch);
  return job;
}

// ---------------------------------------------------------------------------------------------
// The rows.

std::vector<Row> matrix_rows() {
  std::vector<Row> rows;
  const auto add = [&rows](std::string name, Answer answer, json patch, json checked = {}) {
    rows.push_back({std::move(name), answer, std::move(patch), std::move(checked)});
  };
  const Answer E = Answer::enclosure;

  // Every sampler with every randomization (make_sampler.cpp).
  for (const char* type : {"independent", "stratified", "multijitter", "latin-hypercube", "zsobol", "padded-sobol"})
    add(std::string("sampler ") + type, E, {{"sampler", {{"type", type}}}});
  for (const char* type : {"halton", "hammersley"})
    for (const char* randomize : {"owen", "permute-digits", "none"})
      add(std::string("sampler ") + type + " " + randomize, E,
          {{"sampler", {{"type", type}, {"randomize", randomize}}}});
  for (const char* randomize : {"owen", "xor-shift", "none"})
    add(std::string("sampler sobol ") + randomize, E, {{"sampler", {{"type", "sobol"}, {"randomize", randomize}}}});

  // The image's own keys.
  for (int spp : {1, 16, 64}) add("spp " + std::to_string(spp), E, {{"spp", spp}, {"resolution", {16, 16}}});
  for (int seed : {0, 1, 123456789}) add("seed " + std::to_string(seed), E, {{"seed", seed}});
  add("camera 0", E, {{"camera", 0}});
  add("resolution 3x5", E, {{"resolution", {3, 5}}, {"spp", 256}});
  add("resolution 2:1", Answer::crop_of_square, {{"resolution", {32, 16}}});
  add("resolution 1:2", Answer::crop_of_square, {{"resolution", {16, 32}}});
  add("resolution 1:1", Answer::crop_of_square, {{"resolution", {16, 16}}});
  for (double b : {0.0, 0.25, 1.0})
    add("background " + std::to_string(b), Answer::furnace, {{"background", {b, b, b}}});

  // Keys that must not change the image.
  for (int threads : {0, 1, 2, 3})
    add("threads " + std::to_string(threads), Answer::same_image, {{"threads", threads}});
  add("output.exr", Answer::same_image, {{"output", {{"exr", "/tmp/matrix.exr"}}}});
  add("output.png", Answer::same_image, {{"output", {{"png", "/tmp/matrix.png"}}}});
  for (bool aovs : {false, true}) add(std::string("output.aovs ") + (aovs ? "true" : "false"), Answer::same_image,
                                      {{"output", {{"aovs", aovs}}}});
  add("reference", Answer::same_image, {{"reference", "configs/scenes/closed-sphere-albedo-0.5.gltf"}});

  // Adaptive sampling, 1 to 4 rounds and the other two keys.
  for (int rounds = 1; rounds <= 4; ++rounds)
    add("adaptive rounds " + std::to_string(rounds), E, {{"adaptive", {{"rounds", rounds}, {"pilot_spp", 8}}}});
  for (double share : {0.0, 0.5, 1.0})
    add("adaptive uniform_share " + std::to_string(share), E,
        {{"adaptive", {{"rounds", 3}, {"pilot_spp", 16}, {"uniform_share", share}}}});

  // The integrator: depth, NEE and MIS, hemisphere, light sampling, branching, hide_emitters.
  for (int depth : {-1, 0, 1, 2, 5})
    add("max_depth " + std::to_string(depth), E,
        {{"integrator",
          {{"max_depth", depth}, {"roulette", {{"mode", depth == -1 ? "albedo" : "off"}, {"start_depth", 0}}}}}});
  for (const char* hemisphere : {"cosine", "uniform"})
    for (const char* light_sampling : {"area", "solid_angle"})
      for (bool nee : {false, true})
        for (bool mis : {false, true})
          for (bool hide : {false, true})
            add(std::string("hemisphere ") + hemisphere + ", light_sampling " + light_sampling + ", nee " +
                    (nee ? "on" : "off") + ", mis " + (mis ? "on" : "off") + (hide ? ", hide_emitters" : ""),
                E,
                {{"integrator", {{"hemisphere", hemisphere}, {"light_sampling", light_sampling}, {"nee", nee},
                                 {"mis", mis}, {"hide_emitters", hide}}}});
  for (int branching : {1, 2, 3})
    for (bool nee : {false, true})
      for (const char* roulette : {"off", "fixed"})
        add("branching " + std::to_string(branching) + (nee ? " with" : " without") + " nee, roulette " + roulette, E,
            {{"integrator",
              {{"branching", branching},
               {"nee", nee},
               {"roulette", {{"mode", roulette}, {"p", 0.6}, {"start_depth", 1}}}}}});

  // Roulette: every mode from every start depth below, at and above max_depth, on 4 bounces.
  for (const char* mode : {"off", "fixed", "albedo", "throughput"})
    for (int start : {0, 1, 2, 3, 5})
      for (const char* hemisphere : {"cosine", "uniform"})
        add(std::string("roulette ") + mode + " from " + std::to_string(start) + ", " + hemisphere, E,
            {{"integrator", {{"max_depth", 4}, {"hemisphere", hemisphere},
                             {"roulette", {{"mode", mode}, {"p", 0.7}, {"start_depth", start}}}}}});
  for (double p : {0.25, 0.5, 1.0})
    add("roulette fixed p " + std::to_string(p) + " from 0 at max_depth 1", E,
        {{"integrator",
          {{"max_depth", 1}, {"nee", false}, {"roulette", {{"mode", "fixed"}, {"p", p}, {"start_depth", 0}}}}},
         {"spp", 256}});

  // Where specular surfaces meet lights: the mirror and glass spheres of cornell-spheres.gltf,
  // each direct-light strategy against BSDF sampling alone, then branching against branching 1.
  const json bsdf_only = {{"integrator", {{"nee", false}}}};
  for (const char* light_sampling : {"area", "solid_angle"})
    for (bool mis : {true, false})
      add(std::string("specular: nee, mis ") + (mis ? "on" : "off") + ", " + light_sampling + " vs bsdf sampling",
          Answer::same_as_checked,
          {{"seed", 11}, {"integrator", {{"nee", true}, {"mis", mis}, {"light_sampling", light_sampling}}}}, bsdf_only);
  for (int branching : {2, 3})
    for (bool nee : {false, true})
      add("specular: branching " + std::to_string(branching) + (nee ? " with" : " without") + " nee vs branching 1",
          Answer::same_as_checked,
          {{"seed", 13}, {"spp", 128}, {"integrator", {{"branching", branching}, {"nee", nee}}}},
          {{"integrator", {{"branching", 1}, {"nee", nee}}}});
  return rows;
}

// ---------------------------------------------------------------------------------------------
// The schema: every leaf key of the canonical job and, for the keys with a list of values, the
// list, as the parser itself states it.

const char* kSchemaScene = "configs/scenes/closed-sphere-albedo-0.5.gltf";

void collect_leaves(const json& value, const std::string& prefix, std::map<std::string, json>& leaves) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [key, child] : value.items())
      collect_leaves(child, prefix.empty() ? key : prefix + "." + key, leaves);
  } else {
    leaves[prefix] = value;
  }
}

json at_path(const std::string& path, const json& value) {
  const size_t dot = path.find('.');
  if (dot == std::string::npos) return {{path, value}};
  return {{path.substr(0, dot), at_path(path.substr(dot + 1), value)}};
}

// The values the parser lists for `path` ("expected one of "a", "b", got ..."), or none.
std::vector<std::string> listed_values(const json& job, const std::string& path) {
  try {
    parse_job(patched(job, at_path(path, "not-a-value")));
  } catch (const InputError& error) {
    const std::string message = error.what();
    const size_t start = message.find("expected one of ");
    if (start == std::string::npos) return {};
    std::vector<std::string> values;
    size_t at = start;
    const size_t end = message.find(", got ", start);
    while ((at = message.find('"', at)) != std::string::npos && at < end) {
      const size_t close = message.find('"', at + 1);
      values.push_back(message.substr(at + 1, close - at - 1));
      at = close + 1;
    }
    return values;
  }
  return {};
}

// key path -> the values a row must give it (empty: any one value).
std::map<std::string, std::set<std::string>> schema() {
  const json minimal = {{"scene", kSchemaScene}};
  std::map<std::string, json> leaves;
  collect_leaves(parse_job(minimal).canonical, "", leaves);
  collect_leaves(parse_job(patched(minimal, {{"adaptive", json::object()}})).canonical, "", leaves);
  leaves.erase("adaptive");  // null when absent: its keys are the leaves
  std::map<std::string, std::set<std::string>> keys;
  for (const auto& [path, value] : leaves) {
    std::set<std::string>& values = keys[path];
    if (value.is_boolean()) values = {"false", "true"};
    for (const std::string& v : listed_values(minimal, path)) values.insert(json(v).dump());
  }
  // The sampler's keys depend on its type: each type with each of its randomizations.
  keys.erase("sampler.type");
  keys.erase("sampler.randomize");
  for (const std::string& type : listed_values(minimal, "sampler.type")) {
    const json typed = patched(minimal, {{"sampler", {{"type", type}}}});
    std::vector<std::string> randomizations = listed_values(typed, "sampler.randomize");
    if (randomizations.empty()) randomizations = {""};
    for (const std::string& r : randomizations) keys["sampler"].insert(r.empty() ? type : type + " " + r);
  }
  return keys;
}

// The (key path, value) pairs a row's job sets (its base job's and its patch's), with the
// sampler as "type randomize".
std::map<std::string, std::set<std::string>> covered(const std::vector<Row>& rows) {
  std::map<std::string, std::set<std::string>> keys;
  for (const Row& row : rows) {
    std::map<std::string, json> leaves;
    json patch = patched(base_job(row.answer), row.patch);
    if (patch.contains("sampler")) {
      const json sampler = canonical_sampler(patch["sampler"], "sampler");
      keys["sampler"].insert(sampler["type"].get<std::string>() +
                             (sampler.contains("randomize") ? " " + sampler["randomize"].get<std::string>() : ""));
      patch.erase("sampler");
    }
    collect_leaves(patch, "", leaves);
    for (const auto& [path, value] : leaves) keys[path].insert(value.dump());
  }
  return keys;
}

TEST(ConfigurationMatrix, EveryKeyAndValueOfTheSchemaHasARow) {
  const auto rows_cover = covered(matrix_rows());
  const auto keys = schema();
  EXPECT_GE(keys.size(), 20u);  // the walk found the schema, not an empty object
  for (const auto& [path, values] : keys) {
    const auto found = rows_cover.find(path);
    ASSERT_TRUE(found != rows_cover.end()) << "job key " << path << " has no row in the configuration matrix";
    for (const std::string& value : values)
      EXPECT_TRUE(found->second.count(value)) << "job key " << path << " = " << value << " has no row";
  }
  // The named values, which the schema does not list.
  const std::map<std::string, std::set<std::string>> named = {
      {"integrator.branching", {"1", "2", "3"}},
      {"adaptive.rounds", {"1", "2", "3", "4"}},
      {"integrator.roulette.start_depth", {"0", "1", "2", "3", "5"}},
      {"resolution", {"[32,16]", "[16,16]", "[16,32]"}},
      {"threads", {"0", "1", "2", "3"}}};
  for (const auto& [path, values] : named)
    for (const std::string& value : values) EXPECT_TRUE(rows_cover.at(path).count(value)) << path << " = " << value;
}

TEST(ConfigurationMatrix, TheSchemaWalkSeesTheParsersLists) {
  // The walk must find what the parser lists, or a new value would not be asked for.
  const auto keys = schema();
  EXPECT_EQ(keys.at("integrator.roulette.mode"),
            (std::set<std::string>{"\"albedo\"", "\"fixed\"", "\"off\"", "\"throughput\""}));
  EXPECT_EQ(keys.at("integrator.nee"), (std::set<std::string>{"false", "true"}));
  EXPECT_TRUE(keys.at("sampler").count("sobol xor-shift"));
  EXPECT_TRUE(keys.at("sampler").count("zsobol"));
  EXPECT_EQ(keys.at("sampler").size(), 15u);
  EXPECT_TRUE(keys.count("adaptive.uniform_share"));
}

// ---------------------------------------------------------------------------------------------
// The answers.

// The survival probability roulette uses at each depth in the closed sphere, where every
// cosine-sampled bounce has weight exactly a; empty when the sampled cosine decides it.
std::optional<std::vector<double>> enclosure_survival(const Job& job, int depth_cap) {
  const RouletteSettings& roulette = job.integrator.roulette;
  std::vector<double> survival(depth_cap, 1.0);
  float throughput = 1.0f;
  for (int depth = 0; depth < depth_cap; ++depth) {
    float next = throughput * float(kAlbedo);
    if (roulette.mode == RouletteMode::off || depth < roulette.start_depth) {
      throughput = next;
      continue;
    }
    float p = 1.0f;
    switch (roulette.mode) {
      case RouletteMode::fixed: p = float(roulette.p); break;
      case RouletteMode::albedo: p = float(kAlbedo); break;
      case RouletteMode::throughput:
        if (job.integrator.hemisphere != Hemisphere::cosine) return std::nullopt;
        p = std::clamp(next, 0.05f, 1.0f);
        break;
      case RouletteMode::off: break;
    }
    survival[depth] = p;
    throughput = next * (1.0f / p);
  }
  return survival;
}

// Counters of the closed sphere, where every bounce ray hits a wall: a branch makes bounce k
// (k = 1..cap) when it survived roulette at depths 0..k-1, so with S_k = prod_{j<k} P_j it
// makes E[N] = sum_k S_k bounce rays, E[N^2] = sum_k (2k - 1) S_k, and reaches the cap with
// probability S_cap. Branches are independent, so totals are within kSigmas of
// branches E[N] with standard deviation sqrt(branches Var[N]); exact without roulette.
// `degenerate` paths end at their first hit (an unrandomized sequence's point 0, see below).
void expect_enclosure_counters(const Job& job, const RenderCounters& counters, uint64_t degenerate,
                               const std::string& name) {
  const uint64_t paths = uint64_t(job.width) * job.height * job.spp;
  EXPECT_EQ(counters.camera_paths, paths) << name;
  EXPECT_EQ(counters.camera_rays, paths) << name;
  EXPECT_EQ(counters.discarded_samples, 0u) << name;
  const bool unbounded = job.integrator.max_depth == kUnboundedDepth;
  const int cap = unbounded ? kSafetyCapDepth : job.integrator.max_depth;
  if (cap == 0) {
    EXPECT_EQ(counters.bounce_rays, 0u) << name;
    EXPECT_EQ(counters.depth_cut_paths, paths) << name;
    return;
  }
  const auto survival = enclosure_survival(job, cap);
  if (!survival) return;
  double reach = 1.0, mean = 0.0, second = 0.0;
  for (int k = 1; k <= cap; ++k) {
    reach *= (*survival)[k - 1];
    mean += reach;
    second += (2.0 * k - 1.0) * reach;
  }
  const double branches = double(paths - degenerate) * job.integrator.branching;
  const double bounce_sd = std::sqrt(branches * std::max(0.0, second - mean * mean));
  EXPECT_NEAR(double(counters.bounce_rays), branches * mean, kSigmas * bounce_sd + 0.5) << name << ": bounce rays";
  const uint64_t cut = unbounded ? counters.safety_cap_paths : counters.depth_cut_paths;
  EXPECT_NEAR(double(cut), branches * reach, kSigmas * std::sqrt(branches * reach * (1.0 - reach)) + 0.5)
      << name << ": paths cut at the depth cap";
  if (unbounded) {
    EXPECT_EQ(counters.depth_cut_paths, 0u) << name;
  }
}

unsigned render_threads(const Job& job) {
  return job.threads ? job.threads : std::max(1u, std::thread::hardware_concurrency());
}

// The image mean's standard error: from the pixels' own variances, or from the spread of the
// pixel means when a pixel has one sample (every pixel of the sphere has the same expectation).
double enclosure_standard_error(const Film& film) {
  const testing::ImageMean m = image_mean(film, 0);
  const int n = film.width() * film.height();
  double spread = 0.0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) spread += std::pow(film.pixel_stats(x, y).mean.x - m.mean, 2);
  return std::max(m.standard_error, n > 1 ? std::sqrt(spread / (n - 1) / n) : 0.0);
}

void check_enclosure(const Row& row) {
  const json job_json = patched(base_job(Answer::enclosure), row.patch);
  const Job job = parse_job(job_json);
  const testing::Rendered r = render_job(job_json, render_threads(job));
  const int d = job.integrator.max_depth;
  const double series = d == kUnboundedDepth ? 1.0 : 1.0 - std::pow(kAlbedo, d + 1);
  const double expected = series / (1.0 - kAlbedo) - (job.integrator.hide_emitters ? 1.0 : 0.0);
  const testing::ImageMean m = image_mean(r.film, 0);
  const double standard_error = enclosure_standard_error(r.film);
  // An unrandomized sequence's point 0 is 0 in every dimension: its cosine-sampled direction
  // is the horizon, of weight 0, so in every pixel one path of spp ends at its first hit,
  // losing at most the L - Le of its bounces. Its error is deterministic, bounded by that.
  const bool unrandomized = job.sampler.value("randomize", "") == "none";
  const double lost = unrandomized ? (expected - (job.integrator.hide_emitters ? 0.0 : 1.0)) / job.spp : 0.0;
  EXPECT_NEAR(m.mean, expected - lost / 2.0, kSigmas * standard_error + lost / 2.0 + 1e-5)
      << row.name << ": image mean";
  expect_enclosure_counters(job, r.counters, unrandomized ? job.width * job.height : 0, row.name);
}

void check_furnace(const Row& row) {
  const json job_json = patched(base_job(Answer::furnace), row.patch);
  const Job job = parse_job(job_json);
  const testing::Rendered r = render_job(job_json);
  // The centre 6x6 pixels lie on the sphere; cosine sampling makes each estimate exactly 0.8 b.
  const testing::ImageMean m = region_mean(r.film, 0, 9, 9, 15, 15);
  EXPECT_NEAR(m.mean, double(0.8f * float(job.background.x)), 1e-6) << row.name;
  EXPECT_EQ(m.standard_error, 0.0) << row.name;
}

void check_same_image(const Row& row) {
  const json base = base_job(Answer::same_image);
  const json job_json = patched(base, row.patch);
  const Job job = parse_job(job_json);
  EXPECT_EQ(job.hash, parse_job(base).hash) << row.name << ": the key must not enter the job hash";
  const Image expected = render_job(base, 1).film.to_image(true);
  const Image image = render_job(job_json, render_threads(job)).film.to_image(true);
  ASSERT_EQ(image.data.size(), expected.data.size()) << row.name;
  EXPECT_EQ(0, std::memcmp(image.data.data(), expected.data.data(), image.data.size() * sizeof(float))) << row.name;
}

// Blocks of `block` x `block` pixels of images a and b, a's block at (ax + i, y) against b's at
// (bx + i, y), over `width` columns: every block's mean of every channel within kBlockSigmas.
void expect_blocks_agree(const Film& a, int ax, const Film& b, int bx, int width, int block, const std::string& name) {
  int compared = 0;
  for (int y = 0; y + block <= a.height(); y += block)
    for (int x = 0; x + block <= width; x += block)
      for (int c = 0; c < 3; ++c, ++compared) {
        const testing::ImageMean p = region_mean(a, c, ax + x, y, ax + x + block, y + block);
        const testing::ImageMean q = region_mean(b, c, bx + x, y, bx + x + block, y + block);
        EXPECT_NEAR(p.mean, q.mean, kBlockSigmas * std::hypot(p.standard_error, q.standard_error) + 1e-6)
            << name << ": block at (" << x << ", " << y << "), channel " << c;
      }
  EXPECT_GE(compared, 48) << name;
}

void check_same_as_checked(const Row& row) {
  const json base = base_job(Answer::same_as_checked);
  const testing::Rendered image = render_job(patched(base, row.patch));
  const testing::Rendered checked = render_job(patched(base, row.checked_patch));
  expect_blocks_agree(image.film, 0, checked.film, 0, image.film.width(), 4, row.name);
}

void check_crop_of_square(const Row& row) {
  const json job_json = patched(base_job(Answer::crop_of_square), row.patch);
  const Job job = parse_job(job_json);
  const int w = int(job.width), h = int(job.height);
  // The square of the same height has the same pixels; the narrower image's columns are the
  // centre columns of the wider.
  const json square_json = patched(job_json, {{"resolution", {h, h}}, {"seed", 99}});
  const testing::Rendered image = render_job(job_json);
  const testing::Rendered square = render_job(square_json);
  if (w >= h)
    expect_blocks_agree(image.film, (w - h) / 2, square.film, 0, h, 4, row.name);
  else
    expect_blocks_agree(image.film, 0, square.film, (h - w) / 2, w, 4, row.name);
}

void check(const Row& row) {
  switch (row.answer) {
    case Answer::enclosure: return check_enclosure(row);
    case Answer::furnace: return check_furnace(row);
    case Answer::same_image: return check_same_image(row);
    case Answer::same_as_checked: return check_same_as_checked(row);
    case Answer::crop_of_square: return check_crop_of_square(row);
  }
}

class ConfigurationMatrixRow : public ::testing::TestWithParam<Row> {};

TEST_P(ConfigurationMatrixRow, MatchesItsKnownAnswer) { check(GetParam()); }

std::string row_test_name(const ::testing::TestParamInfo<Row>& info) {
  std::string name = std::to_string(info.index) + "_";
  for (char c : info.param.name) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(ConfigurationMatrix, ConfigurationMatrixRow, ::testing::ValuesIn(matrix_rows()),
                         row_test_name);

}  // namespace
}  // namespace mcrt
