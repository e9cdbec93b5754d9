// Randomized samplers are unbiased: over independent trials (seed hash(K, t)), the mean
// estimate of an integral with a known value lies within 4 standard errors of it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "samplers/integrands.h"

namespace mcrt {
namespace {

TEST(Unbiasedness, RandomizedSamplersMeanWithinFourSigma) {
  for (const char* spec :
       {R"({"type": "independent"})", R"({"type": "stratified"})", R"({"type": "multijitter"})",
        R"({"type": "latin-hypercube"})", R"({"type": "halton", "randomize": "permute-digits"})",
        R"({"type": "halton", "randomize": "owen"})",
        R"({"type": "hammersley", "randomize": "permute-digits"})",
        R"({"type": "hammersley", "randomize": "owen"})",
        R"({"type": "sobol", "randomize": "xor-shift"})",
        R"({"type": "sobol", "randomize": "owen"})", R"({"type": "zsobol"})",
        R"({"type": "padded-sobol"})"}) {
    for (const char* name : {"disk", "triangle", "ball4", "ball6", "cosines6"}) {
      const Integrand& integrand = *find_integrand(name);
      // 64 points per trial: coarse enough that the randomization, not the points, matters.
      const IntegrationError error =
          integration_error(integrand, nlohmann::json::parse(spec), 64, 400, 31, {2, 9, 0});
      ASSERT_GT(error.estimate_standard_error, 0.0) << spec << " " << name;
      EXPECT_NEAR(error.mean_estimate, integrand.exact, 4.0 * error.estimate_standard_error)
          << spec << " " << name;
    }
  }
}

// Deterministic `none` sequences have no spread over trials: the same estimate every time.
TEST(Unbiasedness, UnrandomizedSequencesRepeat) {
  const IntegrationError error = integration_error(
      *find_integrand("disk"), nlohmann::json::parse(R"({"type": "sobol", "randomize": "none"})"),
      64, 8, 1, {0, 0, 0});
  EXPECT_EQ(error.estimate_standard_error, 0.0);
}

}  // namespace
}  // namespace mcrt
