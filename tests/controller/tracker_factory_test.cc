#include "controller/tracker_factory.h"

#include <gtest/gtest.h>

#include <string>

#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

TEST(MakeTracker, MakesEachTypeWithItsConfigAndTheSpeed) {
  TrackerConfig config;
  config.max_speed_mps = 0.5;
  config.geometric.lateral_gain = 2.0;
  config.mpc.horizon_steps = 12;
  const std::unique_ptr<PathTracker> geometric = MakeTracker("geometric", config);
  const auto* g = dynamic_cast<const GeometricTracker*>(geometric.get());
  ASSERT_NE(g, nullptr);
  GeometricTracker::Config expected_geometric = config.geometric;
  expected_geometric.speed_mps = 0.5;  // the config's speed, over the tracker's own
  EXPECT_EQ(g->config(), expected_geometric);

  config.type = "mpc";
  const std::unique_ptr<PathTracker> mpc = MakeTracker(config);
  const auto* m = dynamic_cast<const MpcTracker*>(mpc.get());
  ASSERT_NE(m, nullptr);
  MpcTracker::Config expected_mpc = config.mpc;
  expected_mpc.speed.max_speed_mps = 0.5;
  EXPECT_EQ(m->config(), expected_mpc);
  EXPECT_EQ(mpc->rate_hz(), 10.0);
}

TEST(MakeTracker, RejectsAnUnknownTypeOrABadConfigNamingTheField) {
  try {
    MakeTracker("pure_pursuit", TrackerConfig{});
    FAIL() << "accepted an unknown type";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'type'"), std::string::npos) << message;
    EXPECT_NE(message.find("geometric, mpc"), std::string::npos) << message;
  }
  TrackerConfig bad;
  bad.mpc.step_s = 0.0;
  EXPECT_THROW(MakeTracker(bad), InputError);
  EXPECT_THROW(bad.Validate(), InputError);
  bad.type = "geometric";  // only the chosen tracker's config is checked
  EXPECT_NO_THROW(MakeTracker(bad));
  EXPECT_NO_THROW(bad.Validate());
  EXPECT_THROW(bad.mpc.Validate(), InputError);
  bad.max_speed_mps = 4.0;  // the speed is checked for either
  EXPECT_THROW(bad.Validate(), FieldError);
}

TEST(TrackerConfig, TrackersKeepTheirConfigAndTheDefaultsAreTheDocumentedOnes) {
  // The trackers keep the config they are given (a changed one, so that a constructor that
  // reset it to the defaults would show).
  const TrackerConfig defaults;
  EXPECT_EQ(defaults.type, "mpc");
  MpcTracker::Config mpc_changed;
  mpc_changed.horizon_steps = 5;
  mpc_changed.step_s = 0.2;
  ASSERT_NE(mpc_changed, MpcTracker::Config{});
  EXPECT_EQ(MpcTracker(mpc_changed).config(), mpc_changed);
  GeometricTracker::Config geometric_changed;
  geometric_changed.lateral_gain *= 2.0;
  ASSERT_NE(geometric_changed, GeometricTracker::Config{});
  EXPECT_EQ(GeometricTracker(geometric_changed).config(), geometric_changed);
  DenseQpSolver::Config qp_changed;
  qp_changed.max_iterations *= 2;
  ASSERT_NE(qp_changed, DenseQpSolver::Config{});
  EXPECT_EQ(DenseQpSolver(qp_changed).config(), qp_changed);

  // The documented defaults (VT&R3's 10 Hz, 9 steps of 0.15 s, 2 rad/s; the paper's 0.8 m/s).
  const MpcTracker::Config& mpc = defaults.mpc;
  EXPECT_EQ(mpc.rate_hz, 10.0);
  EXPECT_EQ(mpc.horizon_steps, 9);
  EXPECT_EQ(mpc.step_s, 0.15);
  EXPECT_EQ(mpc.max_angular_radps, 2.0);
  EXPECT_EQ(mpc.speed.max_speed_mps, 0.8);
  EXPECT_EQ(mpc.speed.speeds_mps, (std::vector<double>{1.5, 1.0, 0.8, 0.6}));
  EXPECT_EQ(mpc.speed.planned_decel_mps2, 0.4);
  EXPECT_EQ(mpc.max_linear_accel_mps2, 1.0);

  // The defaults also drive the objects: the plan has the configured horizon.
  MpcTracker tracker(mpc);
  LocalPath path;
  for (int i = 0; i < 30; ++i) path.points.push_back({.x_m = 0.1 * i});
  tracker.Update(path);
  EXPECT_EQ(tracker.plan().commands.rows(), mpc.horizon_steps);
}

}  // namespace
}  // namespace vtrb::controller
