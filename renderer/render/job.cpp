#include "render/job.h"

#include <cstdio>
#include <iostream>
#include <fstream>
#include <iterator>

#include "samplers/sampler.h"
#include "util/hash.h"
#include "util/input_error.h"
#include "util/json_depth.h"
#include "util/json_reader.h"

namespace mcrt {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kMaxResolution = 16384;
constexpr uint32_t kMaxSpp = 1u << 20;
constexpr uint32_t kMaxAdaptiveRounds = 16;  // each round is a pass over the image
constexpr int kMaxBranching = 64;

std::string hemisphere_name(Hemisphere h) { return h == Hemisphere::cosine ? "cosine" : "uniform"; }

std::string roulette_name(RouletteMode m) {
  switch (m) {
    case RouletteMode::off: return "off";
    case RouletteMode::fixed: return "fixed";
    case RouletteMode::albedo: return "albedo";
    case RouletteMode::throughput: return "throughput";
  }
  return "?";
}

RouletteMode roulette_mode(const std::string& name) {
  if (name == "off") return RouletteMode::off;
  if (name == "fixed") return RouletteMode::fixed;
  if (name == "albedo") return RouletteMode::albedo;
  return RouletteMode::throughput;
}

void require_file(const fs::path& path, const std::string& key_path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw InputError(key_path, "file not found: " + quoted_prefix(path.string()));
}

void require_parent_directory(const fs::path& path, const std::string& key_path) {
  const fs::path parent = path.parent_path();
  std::error_code error;
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw InputError(key_path, "directory does not exist: " + quoted_prefix(parent.string()));
}

std::optional<fs::path> optional_path(JsonReader& reader, const std::string& key) {
  const std::string s = reader.string(key, "");
  if (!reader.has(key)) return std::nullopt;
  if (s.empty()) throw InputError(reader.key_path(key), "expected a non-empty path or null");
  return fs::path(s);
}

glm::dvec3 parse_rgb(JsonReader& reader, const std::string& key) {
  const nlohmann::json& v = reader.value(key);
  if (v.is_null()) return glm::dvec3(0.0);
  const std::string where = reader.key_path(key);
  if (!v.is_array() || v.size() != 3) throw InputError(where, "expected [r, g, b], got " + shown_json(v));
  glm::dvec3 rgb;
  for (int c = 0; c < 3; ++c) {
    if (!v[c].is_number() || !(v[c].get<double>() >= 0.0) || !(v[c].get<double>() <= 1e30))
      throw InputError(where + "[" + std::to_string(c) + "]", "expected a finite number >= 0, got " + shown_json(v[c]));
    rgb[c] = v[c].get<double>();
  }
  return rgb;
}

void parse_resolution(JsonReader& reader, Job& job) {
  const nlohmann::json& v = reader.value("resolution");
  if (v.is_null()) return;
  if (!v.is_array() || v.size() != 2) throw InputError("resolution", "expected [width, height], got " + shown_json(v));
  for (int i = 0; i < 2; ++i) {
    if (!v[i].is_number_integer() || v[i].get<int64_t>() < 1 || v[i].get<int64_t>() > kMaxResolution)
      throw InputError("resolution[" + std::to_string(i) + "]",
                       "expected an integer in [1, " + std::to_string(kMaxResolution) + "], got " + shown_json(v[i]));
  }
  job.width = v[0].get<uint32_t>();
  job.height = v[1].get<uint32_t>();
}

IntegratorSettings parse_integrator(const nlohmann::json& v) {
  IntegratorSettings s;
  if (v.is_null()) return s;
  JsonReader reader(v, "integrator");
  s.max_depth = static_cast<int>(reader.integer("max_depth", s.max_depth, kUnboundedDepth, kSafetyCapDepth));
  s.nee = reader.boolean("nee", s.nee);
  s.mis = reader.boolean("mis", s.mis);
  s.hemisphere = reader.choice("hemisphere", "cosine", {"cosine", "uniform"}) == "cosine" ? Hemisphere::cosine
                                                                                          : Hemisphere::uniform;
  s.light_sampling = reader.choice("light_sampling", "area", {"area", "solid_angle"}) == "area"
                         ? LightSampling::area
                         : LightSampling::solid_angle;
  s.branching = static_cast<int>(reader.integer("branching", s.branching, 1, kMaxBranching));
  s.hide_emitters = reader.boolean("hide_emitters", s.hide_emitters);
  const nlohmann::json& roulette = reader.value("roulette");
  if (!roulette.is_null()) {
    JsonReader rr(roulette, "integrator.roulette");
    s.roulette.mode = roulette_mode(rr.choice("mode", "throughput", {"off", "fixed", "albedo", "throughput"}));
    s.roulette.p = rr.number("p", s.roulette.p, 0.0, 1.0, /*min_exclusive=*/true);
    s.roulette.start_depth = static_cast<int>(rr.integer("start_depth", s.roulette.start_depth, 0, kSafetyCapDepth));
    rr.finish();
  }
  reader.finish();
  return s;
}

void parse_output(const nlohmann::json& v, OutputSettings& output) {
  if (v.is_null()) return;
  JsonReader reader(v, "output");
  output.exr = optional_path(reader, "exr");
  output.png = optional_path(reader, "png");
  output.aovs = reader.boolean("aovs", false);
  reader.finish();
  if (output.exr) require_parent_directory(*output.exr, "output.exr");
  if (output.png) require_parent_directory(*output.png, "output.png");
}

nlohmann::json canonical_json(const Job& job) {
  nlohmann::json j;
  j["scene"] = job.scene.string();
  j["camera"] = job.camera;
  j["resolution"] = {job.width, job.height};
  j["spp"] = job.spp;
  j["seed"] = job.seed;
  j["threads"] = job.threads;
  j["sampler"] = job.sampler;
  j["adaptive"] = job.adaptive ? nlohmann::json{{"pilot_spp", job.adaptive->pilot_spp},
                                                {"rounds", job.adaptive->rounds},
                                                {"uniform_share", job.adaptive->uniform_share}}
                               : nlohmann::json();
  const IntegratorSettings& s = job.integrator;
  j["integrator"] = {{"max_depth", s.max_depth},
                     {"nee", s.nee},
                     {"mis", s.mis},
                     {"hemisphere", hemisphere_name(s.hemisphere)},
                     {"light_sampling", s.light_sampling == LightSampling::area ? "area" : "solid_angle"},
                     {"branching", s.branching},
                     {"hide_emitters", s.hide_emitters},
                     {"roulette",
                      {{"mode", roulette_name(s.roulette.mode)},
                       {"p", s.roulette.p},
                       {"start_depth", s.roulette.start_depth}}}};
  j["background"] = {job.background.x, job.background.y, job.background.z};
  auto path_or_null = [](const std::optional<fs::path>& p) { return p ? nlohmann::json(p->string()) : nlohmann::json(); };
  j["output"] = {{"exr", path_or_null(job.output.exr)}, {"png", path_or_null(job.output.png)}, {"aovs", job.output.aovs}};
  j["reference"] = path_or_null(job.reference);
  return j;
}

std::string hash_of(const nlohmann::json& canonical) {
  nlohmann::json identity = canonical;
  identity.erase("threads");
  identity.erase("output");
  identity.erase("reference");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a_64(identity.dump())));
  return hex;
}

}  // namespace

nlohmann::json read_job_json(const std::string& source) {
  std::string text;
  if (source == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream file(source, std::ios::binary);
    if (!file) throw InputError(source, "cannot read the job file");
    text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  const std::string where = source == "-" ? "stdin" : source;
  // nlohmann's parser recurses once per level: a deep job would overflow the stack (SIGSEGV).
  require_nesting_at_most(text, kMaxJobNesting, where);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    throw InputError(where, std::string("invalid JSON: ") + error.what());
  }
}

Job parse_job(const nlohmann::json& job_json) {
  JsonReader reader(job_json, "");
  Job job;
  job.scene = reader.string("scene", "", /*required=*/true);
  job.camera = static_cast<uint32_t>(reader.integer("camera", 0, 0, 1 << 20));
  parse_resolution(reader, job);
  job.spp = static_cast<uint32_t>(reader.integer("spp", job.spp, 1, kMaxSpp));
  job.seed = static_cast<uint64_t>(reader.integer("seed", 0, 0));
  job.threads = static_cast<uint32_t>(reader.integer("threads", 0, 0, 1024));
  if (const nlohmann::json& sampler = reader.value("sampler"); !sampler.is_null())
    job.sampler = canonical_sampler(sampler, "sampler");
  const nlohmann::json& adaptive = reader.value("adaptive");
  if (!adaptive.is_null()) {
    JsonReader ar(adaptive, "adaptive");
    AdaptiveSettings a;
    a.pilot_spp = static_cast<uint32_t>(ar.integer("pilot_spp", a.pilot_spp, 1, kMaxSpp));
    a.rounds = static_cast<uint32_t>(ar.integer("rounds", a.rounds, 1, kMaxAdaptiveRounds));
    a.uniform_share = ar.number("uniform_share", a.uniform_share, 0.0, 1.0);
    ar.finish();
    if (a.pilot_spp >= job.spp)
      throw InputError("adaptive.pilot_spp", "expected fewer than spp (" + std::to_string(job.spp) +
                                                 ") so that a budget remains to distribute, got " +
                                                 std::to_string(a.pilot_spp));
    job.adaptive = a;
  }
  job.integrator = parse_integrator(reader.value("integrator"));
  job.background = parse_rgb(reader, "background");
  parse_output(reader.value("output"), job.output);
  job.reference = optional_path(reader, "reference");
  reader.finish();

  require_file(job.scene, "scene");
  if (job.reference) require_file(*job.reference, "reference");
  // Building the sampler once validates its whole spec before any rendering.
  make_sampler(job.sampler, "sampler", job.spp, job.seed);
  // Adaptive sampling gives pixels partial sets: the first k < spp samples of a set. Every
  // randomized sampler is unbiased on those except hammersley (render/partial_sets_test.cpp).
  if (job.adaptive && job.sampler.value("type", "") == "hammersley")
    throw InputError("sampler.type",
                     "a sampler whose first samples in a pixel cover all of it, for adaptive sampling "
                     "(hammersley's dimension 0 is (i + u) / spp: a pixel's first k samples lie in its "
                     "first k / spp); got hammersley");

  job.canonical = canonical_json(job);
  job.hash = hash_of(job.canonical);
  return job;
}

}  // namespace mcrt
