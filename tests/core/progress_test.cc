// The progress line's figures, by hand: 40 of 120 simulated seconds after 0.1 s of wall time is
// 33 %, 400x real time and 0.2 s to go; 200 of 2000 samples after 20 s is 10 samples/s, 180 s left.
#include "core/progress.h"

#include <gtest/gtest.h>

namespace heliadapt {
namespace {

TEST(ProgressTest, LineGivesTheRateAndTheTimeLeft) {
  const Progress simulated("task3", 120.0, "s", 0);
  EXPECT_EQ(simulated.Line(40.0, 0.1), "task3: 40 / 120 s (33 %), 400x real time, ETA 0.2 s");
  const Progress campaign("campaign", 2000.0, "samples", 0);
  EXPECT_EQ(campaign.Line(200.0, 20.0), "campaign: 200 / 2000 samples (10 %), 10 samples/s, ETA 180 s");
  EXPECT_EQ(campaign.Line(0.0, 0.0), "campaign: 0 / 2000 samples (0 %)");
  EXPECT_EQ(simulated.Line(40.5, 0.1), "task3: 40.5 / 120 s (33 %), 405x real time, ETA 0.196 s");
}

}  // namespace
}  // namespace heliadapt
