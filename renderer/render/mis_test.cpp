// The MIS weights by value. The mean of an MIS estimator holds for any weights that sum to 1,
// so an image test cannot tell the power heuristic from the balance heuristic; these numbers can.
#include <gtest/gtest.h>

#include "render/sampling_math.h"

namespace mcrt {
namespace {

TEST(PowerHeuristic, SquaresThePdfs) {
  EXPECT_FLOAT_EQ(power_heuristic(1.0f, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(power_heuristic(2.0f, 1.0f), 0.8f);   // the balance heuristic gives 2/3
  EXPECT_FLOAT_EQ(power_heuristic(1.0f, 3.0f), 0.1f);   // balance: 1/4
  EXPECT_FLOAT_EQ(power_heuristic(0.5f, 0.0f), 1.0f);   // the other technique cannot sample it
  EXPECT_NEAR(power_heuristic(1e-3f, 1e3f), 1e-12f, 1e-15f);
}

TEST(PowerHeuristic, KeepsItsValueWhereThePdfsSquaresOverflow) {
  // A tiny light's pdfs reach 1e20: the weight then comes from their quotient.
  EXPECT_NEAR(power_heuristic(1e20f, 1e19f), 1.0f / 1.01f, 1e-6f);
  EXPECT_NEAR(power_heuristic(1e19f, 1e20f), 0.01f / 1.01f, 1e-7f);
  EXPECT_EQ(power_heuristic(0.0f, 0.0f), 0.0f);
}

TEST(PowerHeuristic, WeightsOfAPairSumToOne) {
  for (float p : {1e-4f, 0.2f, 1.0f, 7.0f, 3e4f})
    for (float q : {1e-4f, 0.3f, 1.0f, 11.0f, 2e4f})
      EXPECT_NEAR(power_heuristic(p, q) + power_heuristic(q, p), 1.0f, 1e-6f) << p << " " << q;
}

}  // namespace
}  // namespace mcrt
