#include "controller/local_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot/util/input_error.h"
#include "tests/controller/closed_loop.h"

namespace vtrb::controller {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<Eigen::Vector2d> StraightAlongX(double length_m, double spacing_m = 0.25) {
  std::vector<Eigen::Vector2d> points;
  for (double x = 0.0; x <= length_m + 1e-9; x += spacing_m) points.push_back({x, 0.0});
  return points;
}

TEST(TaughtPath, HeadingAndCurvatureOfACircle) {
  // Radius 5 m turning left from the origin heading +x, vertices every 0.2 m.
  const TaughtPath path(testing::CirclePath(), {});
  EXPECT_NEAR(path.length_m(), 2 * M_PI * 5, 0.01);
  for (double s = 1.0; s < 30.0; s += 1.3) {
    const PathPoint at = path.At(s);
    EXPECT_NEAR(at.curvature_per_m, 0.2, 1e-3) << "s = " << s;
    EXPECT_NEAR(std::remainder(at.heading_rad - s / 5.0, 2 * M_PI), 0.0, 2e-3) << "s = " << s;
    EXPECT_NEAR(std::hypot(at.x_m, at.y_m - 5.0), 5.0, 2e-3) << "s = " << s;
  }
}

TEST(TaughtPath, ClosestPointAndSignedLateralError) {
  const TaughtPath path(StraightAlongX(10.0), {});
  EXPECT_NEAR(path.Closest({4.2, 0.7}, 0.0, 10.0), 4.2, 1e-9);
  EXPECT_NEAR(path.LateralError({4.2, 0.7}, 0.0, 10.0), 0.7, 1e-9);  // left is positive
  EXPECT_NEAR(path.LateralError({4.2, -0.3}, 0.0, 10.0), -0.3, 1e-9);
  // The window limits the search.
  EXPECT_NEAR(path.Closest({4.2, 0.0}, 6.0, 8.0), 6.0, 1e-9);
}

TEST(TaughtPath, RejectsBadInputNamingTheField) {
  EXPECT_THROW(TaughtPath({{0, 0}}, {}), InputError);
  try {
    TaughtPath({{0, 0}, {0, 0}, {1, 0}}, {});
    FAIL() << "duplicate points accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'points'"), std::string::npos) << e.what();
  }
  TaughtPath::Config bad;
  bad.curvature_window_m = 0.0;
  EXPECT_THROW(TaughtPath(StraightAlongX(2.0), bad), InputError);
}

TEST(LocalPathBuilder, ExpressesThePathAheadInTheVehicleFrame) {
  const TaughtPath path(StraightAlongX(20.0), {});
  LocalPathBuilder builder(path, {});
  builder.SetProgress(4.0);
  // 0.3 m left of the path at x = 5, turned 10 deg to the left.
  const LocalPath local = builder.Build(PlanarPose(5.0, 0.3, 10 * kDeg));
  ASSERT_EQ(local.points.size(), 51u);  // 5 m every 0.1 m
  EXPECT_NEAR(local.distance_to_end_m, 15.0, 1e-9);
  EXPECT_NEAR(local.points[0].x_m, -0.3 * std::sin(10 * kDeg), 1e-9);
  EXPECT_NEAR(local.points[0].y_m, -0.3 * std::cos(10 * kDeg), 1e-9);
  EXPECT_NEAR(local.points[0].heading_rad, -10 * kDeg, 1e-9);
  EXPECT_NEAR(std::hypot(local.points[1].x_m - local.points[0].x_m,
                         local.points[1].y_m - local.points[0].y_m),
              0.1, 1e-9);

  // The vehicle's errors from the local path.
  const LocalPathGeometry geometry(local);
  const VehicleOnPath at = LocateVehicle(geometry);
  EXPECT_NEAR(at.error.lateral_m, 0.3, 1e-9);
  EXPECT_NEAR(at.error.heading_rad, 10 * kDeg, 1e-9);
  EXPECT_NEAR(at.remaining_m, 15.0, 1e-9);
  EXPECT_FALSE(geometry.ends_here());
}

TEST(LocalPathBuilder, EndsAtThePathsEndAndCountsDownPastIt) {
  const TaughtPath path(StraightAlongX(20.0), {});
  LocalPathBuilder builder(path, {});
  builder.SetProgress(19.0);
  const LocalPath near_end = builder.Build(PlanarPose(19.55, 0.0, 0.0));
  const LocalPathGeometry near(near_end);
  EXPECT_TRUE(near.ends_here());
  EXPECT_NEAR(near_end.points.back().x_m, 0.45, 1e-9);
  EXPECT_NEAR(LocateVehicle(near).remaining_m, 0.45, 1e-9);

  // 0.2 m past the end: one point, behind the vehicle; the remaining distance is negative.
  const LocalPath past_end = builder.Build(PlanarPose(20.2, 0.05, 0.0));
  ASSERT_EQ(past_end.points.size(), 1u);
  const VehicleOnPath past = LocateVehicle(LocalPathGeometry(past_end));
  EXPECT_NEAR(past.remaining_m, -0.2, 1e-9);
  EXPECT_NEAR(past.error.lateral_m, 0.05, 1e-9);
}

TEST(LocalPathBuilder, FollowsProgressAroundALoopThatEndsWhereItStarts) {
  const TaughtPath path(testing::CirclePath(), {});
  LocalPathBuilder builder(path, {});
  // At the start the closest point is the start, not the (coincident) end.
  builder.Build(PlanarPose(0.0, 0.0, 0.0));
  EXPECT_NEAR(builder.progress_m(), 0.0, 1e-9);
  // Driving around, one call every 0.5 m, progress follows.
  for (double s = 0.5; s <= 31.0; s += 0.5) {
    const PathPoint at = path.At(s);
    builder.Build(PlanarPose(at.x_m, at.y_m, at.heading_rad));
    ASSERT_NEAR(builder.progress_m(), s, 1e-3);
  }
}

TEST(LocalPathBuilder, RejectsBadConfigNamingTheField) {
  const TaughtPath path(StraightAlongX(5.0), {});
  try {
    LocalPathBuilder(path, {.spacing_m = 0.0});
    FAIL() << "accepted spacing 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spacing_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LocalPathBuilder(path, {.length_m = 0.5}), InputError);
}

}  // namespace
}  // namespace vtrb::controller
