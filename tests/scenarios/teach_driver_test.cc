#include "scenarios/teach_driver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/util/input_error.h"
#include "scenes/world.h"
#include "sim/world.h"

namespace vtrb::scenarios {
namespace {

struct DriveResult {
  bool finished = false;
  double sim_s = 0.0;
  double rms_error_m = 0.0;
  double max_error_m = 0.0;
  double min_up_z = 1.0;
  double end_gap_m = 0.0;
};

/// Drives a shipped world's route (or its first `max_distance_m`) with the teach driver on ground
/// truth, 10 Hz control.
DriveResult DriveRoute(const std::string& name, const TeachDriver::Config& config,
                       double max_distance_m = 1e9) {
  scenes::WorldDescription description =
      scenes::LoadWorldDescription(scenes::ResolveWorldFile(name));
  description.texture_size_px = 64;
  const auto dir = std::filesystem::temp_directory_path() / "vtrbench_tests" / ("drive_" + name);
  sim::World world(scenes::GenerateWorld(description, dir), {});
  world.PlaceOnRoute(0.0);
  TeachDriver driver(world.route(), config);

  DriveResult result;
  double sum_sq = 0.0;
  int samples = 0;
  const double time_limit_s = 2.0 * world.route().Length() / config.speed_mps + 30.0;
  while (!driver.finished() && world.t_ns() * 1e-9 < time_limit_s &&
         driver.progress_m() < max_distance_m) {
    const Pose3 T = world.T_world_vehicle();
    world.SetTwist(driver.Update(T, 0.1));
    world.StepFor(100'000'000);
    const double error =
        scenes::DistanceToPolyline(world.route().points(), T.translation().head<2>());
    sum_sq += error * error;
    ++samples;
    result.max_error_m = std::max(result.max_error_m, error);
    result.min_up_z = std::min(result.min_up_z, T.linear()(2, 2));
  }
  result.finished = driver.finished() || driver.progress_m() >= max_distance_m;
  result.sim_s = world.t_ns() * 1e-9;
  result.rms_error_m = std::sqrt(sum_sq / std::max(samples, 1));
  const Eigen::Vector2d end = world.route().PointAt(world.route().Length());
  result.end_gap_m = (world.T_world_vehicle().translation().head<2>() - end).norm();
  return result;
}

TEST(TeachDriver, DrivesTheCampusLoopOnGroundTruth) {
  const DriveResult r = DriveRoute("campus", {});
  EXPECT_TRUE(r.finished);
  // 265 m at up to 0.8 m/s, slower in the corners.
  EXPECT_GT(r.sim_s, 265.0 / 0.85);
  EXPECT_LT(r.sim_s, 265.0 / 0.6);
  // The wander is 5 cm; corners add a little.
  EXPECT_LT(r.rms_error_m, 0.12);
  EXPECT_LT(r.max_error_m, 0.35);
  EXPECT_GT(r.min_up_z, 0.97);
  EXPECT_LT(r.end_gap_m, 0.3);
}

#ifdef VTRB_SLOW_TESTS
TEST(TeachDriver, DrivesTheWholeOffroadLoopOverTerrain) {
  const DriveResult r = DriveRoute("offroad", {});
  EXPECT_TRUE(r.finished);
  EXPECT_LT(r.rms_error_m, 0.15);
  EXPECT_LT(r.max_error_m, 0.45);
  EXPECT_GT(r.min_up_z, 0.95);  // slopes up to ~7 degrees
  EXPECT_LT(r.end_gap_m, 0.3);
}
#else
TEST(TeachDriver, DrivesOverTheOffroadTerrain) {
  // The first 60 m: two hills and a curve (the whole loop is in the slow suite).
  const DriveResult r = DriveRoute("offroad", {}, 60.0);
  EXPECT_TRUE(r.finished);
  EXPECT_LT(r.rms_error_m, 0.15);
  EXPECT_LT(r.max_error_m, 0.45);
  EXPECT_GT(r.min_up_z, 0.95);
}
#endif

TEST(TeachDriver, SeedChangesTheWanderOnly) {
  const scenes::Route route({{0, 0}, {100, 0}});
  TeachDriver::Config config;
  config.wander_m = 0.3;
  TeachDriver a(route, config);
  TeachDriver b(route, config);
  config.seed = 2;
  TeachDriver c(route, config);
  // Same pose, same seed: same command; another seed: another wander.
  const Pose3 T = PlanarPose(10.0, 0.0, 0.0);  // on the route, facing along it
  robot::TwistCommand ta, tb, tc;
  for (int i = 0; i < 20; ++i) {  // let the speed ramp up: the wander scales the yaw rate
    ta = a.Update(T, 0.1);
    tb = b.Update(T, 0.1);
    tc = c.Update(T, 0.1);
  }
  EXPECT_EQ(ta.angular_radps, tb.angular_radps);
  EXPECT_NE(ta.angular_radps, tc.angular_radps);
}

TEST(TeachDriver, RejectsBadConfig) {
  const scenes::Route route({{0, 0}, {10, 0}});
  TeachDriver::Config config;
  config.speed_mps = -1;
  EXPECT_THROW(TeachDriver(route, config), InputError);
}

}  // namespace
}  // namespace vtrb::scenarios
