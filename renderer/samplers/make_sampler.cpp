// make_sampler: the job's "sampler" object -> a Sampler. This file owns every option's default.
//
//   {"type": "independent"}                                  (the default type)
//   {"type": "stratified"}
//   {"type": "multijitter"}
//   {"type": "latin-hypercube"}
//   {"type": "halton",     "randomize": "none" | "permute-digits" | "owen"}   default "owen"
//   {"type": "hammersley", "randomize": "none" | "permute-digits" | "owen"}   default "owen"
//   {"type": "sobol",      "randomize": "none" | "xor-shift" | "owen"}        default "owen"
//   {"type": "zsobol"}
//   {"type": "padded-sobol"}
//
// Each sampler's header documents what it does with the options; docs/samplers.md is the
// user's summary.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "samplers/halton_sampler.h"
#include "samplers/independent_sampler.h"
#include "samplers/latin_hypercube_sampler.h"
#include "samplers/multijitter_sampler.h"
#include "samplers/padded_sobol_sampler.h"
#include "samplers/sampler.h"
#include "samplers/sobol_sampler.h"
#include "samplers/stratified_sampler.h"
#include "samplers/zsobol_sampler.h"
#include "util/input_error.h"
#include "util/json_reader.h"

namespace mcrt {
namespace {

// A JSON choice and the value it stands for; `JsonReader::choice` validates the name.
template <typename Value>
using Choices = std::vector<std::pair<std::string, Value>>;

enum class SamplerType { independent, stratified, multijitter, latin_hypercube, halton, hammersley, sobol,
                         zsobol, padded_sobol };

const Choices<SamplerType> kSamplerTypes = {
    {"independent", SamplerType::independent}, {"stratified", SamplerType::stratified},
    {"multijitter", SamplerType::multijitter},
    {"latin-hypercube", SamplerType::latin_hypercube}, {"halton", SamplerType::halton},
    {"hammersley", SamplerType::hammersley}, {"sobol", SamplerType::sobol},
    {"zsobol", SamplerType::zsobol}, {"padded-sobol", SamplerType::padded_sobol}};

const Choices<DigitRandomization> kDigitRandomizations = {
    {"none", DigitRandomization::none},
    {"permute-digits", DigitRandomization::permute_digits},
    {"owen", DigitRandomization::owen}};

const Choices<SobolRandomization> kSobolRandomizations = {
    {"none", SobolRandomization::none},
    {"xor-shift", SobolRandomization::xor_shift},
    {"owen", SobolRandomization::owen}};

template <typename Value>
std::vector<std::string> names_of(const Choices<Value>& choices) {
  std::vector<std::string> names;
  for (const auto& choice : choices) names.push_back(choice.first);
  return names;
}

template <typename Value>
Value value_of(const Choices<Value>& choices, const std::string& name) {
  for (const auto& [choice_name, value] : choices) {
    if (choice_name == name) return value;
  }
  return choices.front().second;  // unreachable: the name was validated by canonical_sampler
}

}  // namespace

nlohmann::json canonical_sampler(const nlohmann::json& spec, const std::string& key_path) {
  JsonReader reader(spec, key_path);
  const std::string type = reader.choice("type", "independent", names_of(kSamplerTypes));
  nlohmann::json canonical = {{"type", type}};
  switch (value_of(kSamplerTypes, type)) {
    case SamplerType::halton:
    case SamplerType::hammersley:
      canonical["randomize"] = reader.choice("randomize", "owen", names_of(kDigitRandomizations));
      break;
    case SamplerType::sobol:
      canonical["randomize"] = reader.choice("randomize", "owen", names_of(kSobolRandomizations));
      break;
    default:
      break;
  }
  reader.finish();
  return canonical;
}

std::unique_ptr<Sampler> make_sampler(const nlohmann::json& spec, const std::string& key_path,
                                      uint32_t samples_per_pixel, uint64_t seed) {
  if (samples_per_pixel == 0) throw InputError("spp", "at least 1 sample per pixel");
  const nlohmann::json canonical = canonical_sampler(spec, key_path);
  const std::string randomize = canonical.value("randomize", "");
  switch (value_of(kSamplerTypes, canonical["type"].get<std::string>())) {
    case SamplerType::independent:
      return std::make_unique<IndependentSampler>(seed);
    case SamplerType::stratified:
      return std::make_unique<StratifiedSampler>(samples_per_pixel, seed);
    case SamplerType::multijitter:
      return std::make_unique<MultijitterSampler>(samples_per_pixel, seed);
    case SamplerType::latin_hypercube:
      return std::make_unique<LatinHypercubeSampler>(samples_per_pixel, seed);
    case SamplerType::halton:
      return std::make_unique<HaltonSampler>(value_of(kDigitRandomizations, randomize), seed);
    case SamplerType::hammersley:
      return std::make_unique<HammersleySampler>(value_of(kDigitRandomizations, randomize),
                                                 samples_per_pixel, seed);
    case SamplerType::sobol:
      return std::make_unique<SobolSampler>(value_of(kSobolRandomizations, randomize), seed);
    case SamplerType::zsobol:
      return std::make_unique<ZSobolSampler>(samples_per_pixel, seed);
    case SamplerType::padded_sobol:
      return std::make_unique<PaddedSobolSampler>(seed);
  }
  return nullptr;  // unreachable: every type is handled above
}

}  // namespace mcrt
