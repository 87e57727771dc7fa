#include "robot/wheel_odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace vtrb::robot {
namespace {

/// The wheel speeds that give `twist` (well below the wheel speed limit here).
WheelSpeeds For(const TwistCommand& twist, const GrizzlyParams& params) {
  return SkidSteerWheelSpeeds(twist, params);
}

TEST(WheelOdometry, IntegratesAStraightDrive) {
  const GrizzlyParams params;
  WheelOdometry odometry(params);
  for (int i = 0; i < 50; ++i) odometry.Add(For({.linear_mps = 0.8}, params), 0.002);
  const Pose3 motion = odometry.TakeMotion();
  EXPECT_NEAR(motion.translation().x(), 0.08, 1e-9);
  EXPECT_NEAR(motion.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(YawOf(motion), 0.0, 1e-12);
}

TEST(WheelOdometry, FollowsAnArcAndRestartsAfterEachTake) {
  // A quarter circle of radius 2 m at 0.8 m/s (0.4 rad/s): ends at (2, 2), turned 90 degrees.
  const GrizzlyParams params;
  WheelOdometry odometry(params);
  const TwistCommand twist{.linear_mps = 0.8, .angular_radps = 0.4};
  const double duration_s = 0.5 * std::numbers::pi / 0.4;
  const int steps = static_cast<int>(std::round(duration_s / 0.002));
  for (int i = 0; i < steps; ++i) odometry.Add(For(twist, params), duration_s / steps);
  // (Steps of 2 ms: the midpoint rule's error is far below the tolerance.)
  const Pose3 quarter = odometry.TakeMotion();
  EXPECT_NEAR(quarter.translation().x(), 2.0, 1e-5);
  EXPECT_NEAR(quarter.translation().y(), 2.0, 1e-5);
  EXPECT_NEAR(YawOf(quarter), 0.5 * std::numbers::pi, 1e-9);

  // The next motion starts from the vehicle frame of the take: the same arc again, in that frame.
  for (int i = 0; i < steps; ++i) odometry.Add(For(twist, params), duration_s / steps);
  const Pose3 next = odometry.TakeMotion();
  EXPECT_TRUE(next.isApprox(quarter, 1e-6));
  EXPECT_TRUE(odometry.TakeMotion().isApprox(Pose3::Identity()));
}

TEST(WheelOdometry, TurnsByTheCalibratedTrack) {
  // Opposite wheel speeds turn on the spot at (right - left) / (k track).
  GrizzlyParams params;
  params.effective_track_factor = 2.0;
  WheelOdometry odometry(params);
  const double wheel = 1.0;  // rad/s
  odometry.Add(
      {.front_left = -wheel, .front_right = wheel, .rear_left = -wheel, .rear_right = wheel}, 1.0);
  const Pose3 motion = odometry.TakeMotion();
  EXPECT_NEAR(motion.translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR(YawOf(motion), 2.0 * wheel * params.wheel_radius_m / (2.0 * params.track_m), 1e-12);
}

}  // namespace
}  // namespace vtrb::robot
