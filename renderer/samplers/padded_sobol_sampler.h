#pragma once
// `padded-sobol`: Burley 2020, "Practical Hash-based Owen Scrambling" (JCGT 9(4)), Sec. 4's
// shuffled and scrambled Sobol, padded per dimension pair (pbrt-v4's PaddedSobolSampler with
// Owen scrambling). No options; independent of samples_per_pixel.
//
// Each 2D request (dimensions d, d+1) takes Sobol dimensions 0 and 1, a (0, 2)-sequence, at a
// shuffled index: the pixel's sample index after a nested uniform (Owen) scramble of its bits,
// most significant first, keyed by hash(seed, pixel, d). Such a shuffle keeps the bits above
// position m constant over an aligned block of 2^m indices and permutes the bits below, so it
// maps each block onto an aligned block of the sequence, and every aligned block of a (0, 2)-
// sequence is a (0, m, 2)-net:
//   - every power-of-two prefix of a pixel's samples (and every aligned block after it) is a
//     (0, m, 2)-net in every dimension pair, at any sample count, and
//   - any 32-bit index is accepted: the shuffle is a bijection, so indices beyond spp are new
//     points that keep extending the nets (adaptive sampling, sampler.h).
// Then each coordinate is Owen scrambled with its own seed from the same hash. Different pairs
// and pixels are decorrelated by their keys only (there is no joint stratification across pairs:
// that is what padding means). get_1d(d) is the first coordinate of get_2d(d).
#include "samplers/sampler.h"

namespace mcrt {

class PaddedSobolSampler final : public Sampler {
 public:
  explicit PaddedSobolSampler(uint64_t seed);
  double get_1d(const PixelSample& s, uint32_t dimension) const override;
  glm::dvec2 get_2d(const PixelSample& s, uint32_t dimension) const override;

  // The shuffled Sobol index of sample s for dimension pair d (exposed for tests).
  uint32_t shuffled_index(const PixelSample& s, uint32_t dimension) const;

 private:
  uint64_t seed_key_;
};

}  // namespace mcrt
