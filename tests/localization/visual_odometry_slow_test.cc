#include <gtest/gtest.h>

#include "localization/vo/visual_odometry.h"
#include "tests/localization/vo_drift_util.h"

namespace vtrb::localization {
namespace {

using testing::MeasureDrift;
using testing::VoDrift;

// 50 m of the proving_ground route (the straight and the first bend) at noon: ~250 frames.
TEST(VisualOdometry, DriftsLessThanTwoPercentOverFiftyMetresAtNoon) {
  for (const char* features : {"sift", "orb"}) {
    const VoDrift drift = MeasureDrift({.from_m = 0.0, .to_m = 50.0}, features);
    EXPECT_GT(drift.distance_m, 48.0);
    EXPECT_LT(drift.end_error_m, 0.02 * drift.distance_m) << features;
  }
}

}  // namespace
}  // namespace vtrb::localization
