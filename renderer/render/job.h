#pragma once
// The job: everything one render needs, parsed and validated before any work starts.
// docs/job.md is the user's reference; this file owns every default.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace mcrt {

enum class Hemisphere { cosine, uniform };
// How NEE picks a point on the chosen triangle light: uniformly by area, or uniformly over the
// solid angle it subtends (spherical triangle sampling, Arvo 1995).
enum class LightSampling { area, solid_angle };
enum class RouletteMode { off, fixed, albedo, throughput };

struct RouletteSettings {
  RouletteMode mode = RouletteMode::throughput;
  double p = 0.8;       // survival probability for `fixed`
  int start_depth = 3;  // roulette decides from the vertex at this depth on (0 = first hit)
};

struct IntegratorSettings {
  // Bounces after the camera ray: 0 = emission seen directly, 1 = direct light only.
  // kUnboundedDepth = ended by roulette alone, under kSafetyCapDepth.
  int max_depth = 5;
  bool nee = true;
  // With nee: combine light and BSDF sampling by MIS; off = direct light by light sampling alone.
  bool mis = true;
  Hemisphere hemisphere = Hemisphere::cosine;
  LightSampling light_sampling = LightSampling::area;
  int branching = 1;
  RouletteSettings roulette;
  // Mitsuba 3's hide_emitters: camera rays see emitters (and the background) as black; light
  // found after a bounce, by NEE or BSDF sampling, is unchanged.
  bool hide_emitters = false;
};

inline constexpr int kUnboundedDepth = -1;
inline constexpr int kSafetyCapDepth = 1024;

struct AdaptiveSettings {
  uint32_t pilot_spp = 4;
  uint32_t rounds = 1;         // allocations after the pilot, each from every sample taken so far
  double uniform_share = 0.0;  // of each round's samples spread evenly over the pixels
};

struct OutputSettings {
  std::optional<std::filesystem::path> exr;
  std::optional<std::filesystem::path> png;
  bool aovs = false;
};

struct Job {
  std::filesystem::path scene;
  uint32_t camera = 0;
  uint32_t width = 256;
  uint32_t height = 256;
  uint32_t spp = 16;
  uint64_t seed = 0;
  uint32_t threads = 0;  // 0 = all cores
  nlohmann::json sampler = {{"type", "independent"}};
  std::optional<AdaptiveSettings> adaptive;
  IntegratorSettings integrator;
  glm::dvec3 background{0.0};
  OutputSettings output;
  std::optional<std::filesystem::path> reference;

  // The job with every default filled in (the sampler's too), keys sorted: two jobs that
  // render the same image have the same canonical form (`mcrt-render canonical` prints it).
  // `hash` covers all of it except threads, output and reference, which do not change the image.
  nlohmann::json canonical;
  std::string hash;
};

// Validates and fills in defaults; throws InputError naming the first offending key.
Job parse_job(const nlohmann::json& job_json);

// The JSON text of a job file, or of stdin for "-"; InputError if unreadable or not JSON.
nlohmann::json read_job_json(const std::string& source);

}  // namespace mcrt
