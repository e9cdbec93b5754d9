#pragma once
// What a sampler is: a pure function from (pixel, sample index, dimension, seed) to [0,1).
//
// The integrator never knows which sampler it has. It asks for dimension d of sample i in
// pixel p, so an image does not depend on thread count or tile order. The dimensions a
// camera path consumes are fixed and documented in render/dimensions.h.
#include <cstdint>
#include <memory>
#include <string>

#include <glm/vec2.hpp>
#include <nlohmann/json_fwd.hpp>

namespace mcrt {

struct PixelSample {
  uint32_t x = 0;
  uint32_t y = 0;
  uint32_t index = 0;  // sample index within the pixel, 0-based
};

class Sampler {
 public:
  virtual ~Sampler() = default;

  // Dimension `dimension` of sample `s`, in [0, 1). Must accept any sample index: a sampler
  // built for a fixed count N (stratified, Latin hypercube, Hammersley, ...) continues at
  // index >= N with further, independently randomized sets of N points (adaptive sampling
  // relies on this).
  virtual double get_1d(const PixelSample& s, uint32_t dimension) const = 0;

  // Dimensions (dimension, dimension + 1) as one 2D point, stratified jointly where the
  // sampler stratifies in 2D.
  virtual glm::dvec2 get_2d(const PixelSample& s, uint32_t dimension) const = 0;
};

// Builds the sampler a job's "sampler" object describes, e.g. {"type": "sobol",
// "randomize": "owen"}. `key_path` names that object in error messages ("sampler");
// unknown types, unknown keys and bad values throw InputError naming the full key path.
// `samples_per_pixel` is the count fixed-size samplers are designed for; `seed` is the
// job's seed, from which every randomization is derived.
std::unique_ptr<Sampler> make_sampler(const nlohmann::json& spec, const std::string& key_path,
                                      uint32_t samples_per_pixel, uint64_t seed);

// The sampler object with every default filled in ({"type": "sobol"} ->
// {"type": "sobol", "randomize": "owen"}): two specs that build the same sampler give the same
// object. Validates like make_sampler (InputError naming the key path).
nlohmann::json canonical_sampler(const nlohmann::json& spec, const std::string& key_path);

}  // namespace mcrt
