#include "controller/path_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

/// State of a unicycle driven against a straight path along +x (the errors are exact).
struct UnicycleState {
  double x = 0, y = 0, yaw = 0;
};

TEST(GeometricTracker, ConvergesToAStraightPathWithoutOvershoot) {
  GeometricTracker tracker({});
  UnicycleState s{.x = 0, .y = 0.5, .yaw = 0.2};  // 0.5 m left of the path, turned away from it
  double min_y = s.y;
  for (int k = 0; k < 300; ++k) {  // 30 s at 10 Hz
    const robot::TwistCommand u = tracker.Update({.lateral_m = s.y, .heading_rad = s.yaw});
    s.x += u.linear_mps * std::cos(s.yaw) * 0.1;
    s.y += u.linear_mps * std::sin(s.yaw) * 0.1;
    s.yaw += u.angular_radps * 0.1;
    min_y = std::min(min_y, s.y);
  }
  EXPECT_NEAR(s.y, 0.0, 0.01);
  EXPECT_NEAR(s.yaw, 0.0, 0.01);
  EXPECT_GT(min_y, -0.05) << "overshot the path";
  EXPECT_GT(s.x, 20.0);
}

TEST(GeometricTracker, FollowsACircleWithFeedForward) {
  // Radius 10 m turning left: on the path with the right heading, the command is v / R.
  GeometricTracker tracker({});
  robot::TwistCommand u;
  for (int k = 0; k < 50; ++k) u = tracker.Update({.curvature_per_m = 0.1});
  EXPECT_NEAR(u.linear_mps, 0.8, 1e-9);
  EXPECT_NEAR(u.angular_radps, 0.08, 1e-9);
}

TEST(GeometricTracker, RespectsAccelerationAndYawRateLimits) {
  GeometricTracker tracker({});
  const robot::TwistCommand first = tracker.Update({.lateral_m = 50.0});
  EXPECT_NEAR(first.linear_mps, 0.05, 1e-12);  // 0.5 m/s^2 for 0.1 s
  // Feedback asks for -1.2 * 0.05 * 50 = -3 rad/s: clamped to the limit.
  EXPECT_NEAR(first.angular_radps, -tracker.config().max_yaw_rate_radps, 1e-12);
  for (int k = 0; k < 100; ++k) {
    const robot::TwistCommand u = tracker.Update({.lateral_m = 50.0});
    EXPECT_GE(u.angular_radps, -2.0);
  }
  GeometricTracker::Config bad;
  bad.speed_mps = -1;
  EXPECT_THROW(GeometricTracker{bad}, InputError);
}

TEST(GeometricTracker, OnALocalPathSlowsDownAndStopsAtTheEnd) {
  GeometricTracker tracker({});
  // The vehicle drives along x towards the end of a straight path at x = 6.
  double x = 0.0;
  double previous = 0.0;
  for (int k = 0; k < 200; ++k) {
    LocalPath path;
    path.distance_to_end_m = 6.0 - x;
    for (double s = 0.0; s <= std::min(5.0, 6.0 - x) + 1e-9; s += 0.1) {
      path.points.push_back({.x_m = s});
    }
    if (path.points.empty()) path.points.push_back({.x_m = 6.0 - x});
    const robot::TwistCommand u = tracker.Update(path);
    EXPECT_LE(std::abs(u.linear_mps - previous), 0.05 + 1e-12);
    EXPECT_NEAR(u.angular_radps, 0.0, 1e-12);
    previous = u.linear_mps;
    x += u.linear_mps * 0.1;
  }
  EXPECT_EQ(previous, 0.0);
  EXPECT_NEAR(x, 6.0, 0.02);
  // No path: stop.
  EXPECT_LE(tracker.Update(LocalPath{}).linear_mps, 0.0);
}

}  // namespace
}  // namespace vtrb::controller
