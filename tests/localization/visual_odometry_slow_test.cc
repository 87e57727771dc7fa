#include <gtest/gtest.h>

#include "localization/vo/visual_odometry.h"
#include "tests/localization/vo_drift_util.h"

namespace vtrb::localization {
namespace {

using testing::MeasureDrift;
using testing::VoDrift;

// 50 m of the proving_ground route (the straight and the first bend) at noon: ~250 frames. SIFT
// (the reference features) must drift less than 2% of the distance; ORB, with fewer and noisier
// matches, less than 4% (measured: 1.3% and 3.1%).
TEST(VisualOdometry, DriftsLessThanTwoPercentOverFiftyMetresAtNoon) {
  for (const auto& [features, bound] : {std::pair{"sift", 0.02}, std::pair{"orb", 0.04}}) {
    const VoDrift drift = MeasureDrift({.from_m = 0.0, .to_m = 50.0}, features);
    EXPECT_GT(drift.distance_m, 48.0);
    EXPECT_LT(drift.end_error_m, bound * drift.distance_m) << features;
  }
}

}  // namespace
}  // namespace vtrb::localization
