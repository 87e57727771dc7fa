#include "controller/speed_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

/// A local path along +x: straight for straight_m, then curvature curvature_per_m.
LocalPath StraightThenCurve(double straight_m, double curvature_per_m, double distance_to_end_m) {
  LocalPath path;
  path.distance_to_end_m = distance_to_end_m;
  for (int i = 0; i <= 50; ++i) {
    const double s = 0.1 * i;
    path.points.push_back({.x_m = s, .curvature_per_m = s >= straight_m ? curvature_per_m : 0.0});
  }
  return path;
}

TEST(SpeedSchedule, SpeedByCurvatureCappedAtTheMaximum) {
  SpeedScheduleConfig config;
  EXPECT_DOUBLE_EQ(SpeedProfile::Scheduled(0.0, config), 0.8);  // 1.5 capped at 0.8
  EXPECT_DOUBLE_EQ(SpeedProfile::Scheduled(-0.5, config), 0.6);
  config.max_speed_mps = 2.0;
  EXPECT_DOUBLE_EQ(SpeedProfile::Scheduled(0.0, config), 1.5);
  EXPECT_DOUBLE_EQ(SpeedProfile::Scheduled(0.07, config), 1.0);
  EXPECT_DOUBLE_EQ(SpeedProfile::Scheduled(0.2, config), 0.8);
  EXPECT_DOUBLE_EQ(SpeedProfile::Scheduled(0.33, config), 0.6);
}

TEST(SpeedProfile, SlowsBeforeATightCurveWithinThePlannedDeceleration) {
  const SpeedScheduleConfig config;
  const LocalPath path = StraightThenCurve(3.0, 1.0 / 3.0, 100.0);
  const LocalPathGeometry geometry(path);
  const SpeedProfile profile(geometry, config);
  EXPECT_DOUBLE_EQ(profile.At(0.0), 0.8);
  EXPECT_LE(profile.At(3.0 - config.preview_m), 0.6 + 1e-12);  // the preview sees the curve
  EXPECT_DOUBLE_EQ(profile.At(4.0), 0.6);
  // At no point more deceleration than planned: v(s)^2 <= v(s + d)^2 + 2 a d.
  for (int i = 0; i < 50; ++i) {
    const double v0 = profile.At(0.1 * i), v1 = profile.At(0.1 * (i + 1));
    EXPECT_LE(v0 * v0, v1 * v1 + 2 * config.planned_decel_mps2 * 0.1 + 1e-9) << "point " << i;
  }
}

TEST(SpeedProfile, StopsAtThePathsEnd) {
  const SpeedScheduleConfig config;
  const LocalPath path = StraightThenCurve(10.0, 0.0, 2.0);
  const LocalPathGeometry geometry(path);
  const SpeedProfile profile(geometry, config);
  EXPECT_DOUBLE_EQ(profile.At(0.5), 0.8);
  EXPECT_NEAR(profile.At(1.9), std::sqrt(2 * config.planned_decel_mps2 * 0.1), 1e-12);
  EXPECT_EQ(profile.At(2.0 - 0.5 * config.stop_tolerance_m), 0.0);
  EXPECT_EQ(profile.At(2.5), 0.0);
}

TEST(SpeedSchedule, RejectsBadConfigNamingTheField) {
  SpeedScheduleConfig config;
  config.speeds_mps = {1.0, 0.5};
  try {
    config.Validate("test");
    FAIL() << "accepted mismatched sizes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("speed.speeds_mps"), std::string::npos) << e.what();
  }
  config = {};
  config.curvature_bounds_per_m = {0.2, 0.1, 0.3};
  EXPECT_THROW(config.Validate("test"), InputError);
  config = {};
  config.planned_decel_mps2 = 0.0;
  EXPECT_THROW(config.Validate("test"), InputError);
}

}  // namespace
}  // namespace vtrb::controller
