#include "cmd/sampling_commands.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "mcrt_version.h"
#include "samplers/discrepancy.h"
#include "samplers/integrands.h"
#include "samplers/sampler.h"
#include "util/input_error.h"

namespace mcrt {
namespace {

// --flag value pairs (and bare --list), checked against the flags a command takes. Bad input
// is an InputError whose `where` is the flag.
class Flags {
 public:
  Flags(const std::vector<std::string>& args, const std::set<std::string>& known,
        const std::set<std::string>& switches = {}) {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& flag = args[i];
      if (switches.contains(flag)) {
        values_[flag] = "";
      } else if (!known.contains(flag)) {
        throw InputError(flag, "unknown flag");
      } else if (i + 1 == args.size()) {
        throw InputError(flag, "needs a value");
      } else {
        values_[flag] = args[++i];
      }
    }
  }

  bool has(const std::string& flag) const { return values_.contains(flag); }

  std::string text(const std::string& flag, const std::string& fallback = "") const {
    const auto found = values_.find(flag);
    if (found != values_.end()) return found->second;
    if (fallback.empty()) throw InputError(flag, "required");
    return fallback;
  }

  uint64_t integer(const std::string& flag, uint64_t min, uint64_t max, const char* fallback = "") const {
    const std::string value = text(flag, fallback);
    size_t used = 0;
    uint64_t parsed = 0;
    try {
      parsed = std::stoull(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || value.empty() || value[0] == '-' || parsed < min || parsed > max) {
      throw InputError(flag, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                                 "], got \"" + value + "\"");
    }
    return parsed;
  }

  PixelSample pixel() const {
    const std::string value = text("--pixel", "0,0");
    unsigned x = 0, y = 0;
    char end = 0;
    if (std::sscanf(value.c_str(), "%u,%u%c", &x, &y, &end) != 2) {
      throw InputError("--pixel", "X,Y with non-negative integers, got \"" + value + "\"");
    }
    return {x, y, 0};
  }

  // The sampler spec the flags describe, as a job would give it.
  nlohmann::json sampler_spec() const {
    nlohmann::json spec = {{"type", text("--sampler")}};
    if (has("--randomize")) spec["randomize"] = text("--randomize");
    return spec;
  }

 private:
  std::map<std::string, std::string> values_;
};

const std::set<std::string> kSamplerFlags = {"--sampler", "--randomize", "--count", "--pixel", "--seed"};

std::set<std::string> with(std::set<std::string> flags, const std::set<std::string>& more) {
  flags.insert(more.begin(), more.end());
  return flags;
}

// make_sampler from the flags, its key paths translated back to the flags that set them.
std::unique_ptr<Sampler> sampler_from_flags(const Flags& flags, uint32_t count, uint64_t seed) {
  try {
    return make_sampler(flags.sampler_spec(), "sampler", count, seed);
  } catch (const InputError& error) {
    const std::string flag = error.where() == "sampler.randomize" ? "--randomize" : "--sampler";
    const std::string message = error.what();  // "sampler.randomize: expected ..."
    throw InputError(flag, message.substr(error.where().size() + 2));
  }
}

// Runs a command body, turning bad input into the message and exit code 2.
template <typename Body>
int run_command(const char* name, Body body) {
  try {
    return body();
  } catch (const InputError& error) {
    std::cerr << "mcrt-render " << name << ": " << error.what() << "\n";
    return 2;
  }
}

constexpr uint64_t kMaxCount = 1u << 24;

}  // namespace

int samples_command(const std::vector<std::string>& args) {
  return run_command("samples", [&] {
    const Flags flags(args, with(kSamplerFlags, {"--dims"}));
    const uint32_t count = static_cast<uint32_t>(flags.integer("--count", 1, kMaxCount));
    const uint32_t dims = static_cast<uint32_t>(flags.integer("--dims", 1, 4096));
    const auto sampler = sampler_from_flags(flags, count, flags.integer("--seed", 0, UINT64_MAX, "0"));
    PixelSample s = flags.pixel();
    for (uint32_t d = 0; d < dims; ++d) std::cout << (d ? ",d" : "d") << d;
    std::cout << "\n";
    char number[32];
    for (uint32_t i = 0; i < count; ++i) {
      s.index = i;
      for (uint32_t d = 0; d < dims; d += 2) {
        // Pairs through get_2d, as the integrator asks for them.
        const glm::dvec2 pair = d + 1 < dims ? sampler->get_2d(s, d) : glm::dvec2(sampler->get_1d(s, d), 0.0);
        std::snprintf(number, sizeof number, "%.17g", pair.x);
        std::cout << (d ? "," : "") << number;
        if (d + 1 < dims) {
          std::snprintf(number, sizeof number, "%.17g", pair.y);
          std::cout << "," << number;
        }
      }
      std::cout << "\n";
    }
    return 0;
  });
}

int discrepancy_command(const std::vector<std::string>& args) {
  return run_command("discrepancy", [&] {
    const Flags flags(args, kSamplerFlags);
    // Warnock's formula is O(N^2); 2^15 points take a few seconds.
    const uint32_t count = static_cast<uint32_t>(flags.integer("--count", 1, 1u << 15));
    const auto sampler = sampler_from_flags(flags, count, flags.integer("--seed", 0, UINT64_MAX, "0"));
    PixelSample s = flags.pixel();
    std::vector<double> first;
    std::vector<glm::dvec2> pairs;
    for (uint32_t i = 0; i < count; ++i) {
      s.index = i;
      pairs.push_back(sampler->get_2d(s, 0));
      first.push_back(pairs.back().x);
    }
    const nlohmann::json result = {{"sampler", flags.sampler_spec()},
                                   {"count", count},
                                   {"star_discrepancy_1d", star_discrepancy_1d(first)},
                                   {"l2_star_discrepancy_2d", l2_star_discrepancy_2d(pairs)}};
    std::cout << result.dump() << "\n";
    return 0;
  });
}

int integrate_command(const std::vector<std::string>& args) {
  return run_command("integrate", [&] {
    const Flags flags(args, with(kSamplerFlags, {"--integrand", "--trials"}), {"--list"});
    if (flags.has("--list")) {
      for (const Integrand& integrand : integrands()) {
        std::printf("%-9s %uD  exact %.12g  %s\n", integrand.name.c_str(), integrand.dimensions,
                    integrand.exact, integrand.description.c_str());
      }
      return 0;
    }
    const Integrand* integrand = find_integrand(flags.text("--integrand"));
    if (integrand == nullptr) throw InputError("--integrand", "one of the names `integrate --list` prints");
    const uint32_t count = static_cast<uint32_t>(flags.integer("--count", 1, kMaxCount));
    const uint32_t trials = static_cast<uint32_t>(flags.integer("--trials", 1, 1u << 16));
    const uint64_t seed = flags.integer("--seed", 0, UINT64_MAX, "0");
    sampler_from_flags(flags, count, seed);  // validates the flags before the long run
    const IntegrationError error =
        integration_error(*integrand, flags.sampler_spec(), count, trials, seed, flags.pixel());
    const nlohmann::json result = {{"integrand", integrand->name},
                                   {"dims", integrand->dimensions},
                                   {"exact", integrand->exact},
                                   {"sampler", flags.sampler_spec()},
                                   {"count", count},
                                   {"trials", trials},
                                   {"mse", error.mean_squared_error},
                                   {"mse_standard_error", error.standard_error},
                                   {"mean_estimate", error.mean_estimate},
                                   {"renderer_version", kRendererVersion}};
    std::cout << result.dump() << "\n";
    return 0;
  });
}

int sampler_bench_command(const std::vector<std::string>& args) {
  return run_command("sampler-bench", [&] {
    const Flags flags(args, {"--spp"});
    const uint32_t spp = static_cast<uint32_t>(flags.integer("--spp", 1, 1u << 20, "16"));
    const std::vector<nlohmann::json> specs = {
        {{"type", "independent"}},
        {{"type", "stratified"}},
        {{"type", "multijitter"}},
        {{"type", "latin-hypercube"}},
        {{"type", "halton"}, {"randomize", "none"}},
        {{"type", "halton"}, {"randomize", "permute-digits"}},
        {{"type", "halton"}, {"randomize", "owen"}},
        {{"type", "hammersley"}, {"randomize", "owen"}},
        {{"type", "sobol"}, {"randomize", "none"}},
        {{"type", "sobol"}, {"randomize", "xor-shift"}},
        {{"type", "sobol"}, {"randomize", "owen"}},
        {{"type", "zsobol"}},
        {{"type", "padded-sobol"}}};
    // A 128 x 128 image, spp samples each, the 2D requests a path of a few bounces makes
    // (dimensions 0, 2, ..., 10): about 2M get_2d calls per sampler at 16 spp.
    constexpr uint32_t kSide = 128, kDimensionPairs = 6;
    std::printf("%-44s %10s %12s\n", "sampler", "ns/get_2d", "Msamples/s");
    for (const nlohmann::json& spec : specs) {
      const auto sampler = make_sampler(spec, "sampler", spp, 1);
      double checksum = 0.0;
      const auto start = std::chrono::steady_clock::now();
      for (uint32_t y = 0; y < kSide; ++y)
        for (uint32_t x = 0; x < kSide; ++x)
          for (uint32_t i = 0; i < spp; ++i)
            for (uint32_t pair = 0; pair < kDimensionPairs; ++pair) {
              const glm::dvec2 p = sampler->get_2d({x, y, i}, 2 * pair);
              checksum += p.x + p.y;
            }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double calls = static_cast<double>(kSide) * kSide * spp * kDimensionPairs;
      // The checksum's mean (about 1 per call) keeps the loop from being optimized away.
      std::printf("%-44s %10.1f %12.1f   (mean %.3f)\n", spec.dump().c_str(), seconds / calls * 1e9,
                  calls / seconds / 1e6, checksum / calls);
    }
    return 0;
  });
}

}  // namespace mcrt
