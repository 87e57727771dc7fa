#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "robot/gyro.h"
#include "robot/util/input_error.h"
#include "robot/wheel_odometry.h"
#include "tests/sim/sim_test_util.h"

namespace vtrb::sim {
namespace {

using testing::FlatWorld;
using testing::TestDir;

/// Fails the test on any MuJoCo warning raised while the world was used.
class WorldTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (world_) {
      EXPECT_EQ(world_->WarningCount(), 0) << "MuJoCo raised warnings";
    }
  }
  World& MakeWorld(const World::Config& config = {}) {
    world_ = std::make_unique<World>(FlatWorld(TestDir()), config);
    return *world_;
  }
  std::unique_ptr<World> world_;
};

/// Mean forward speed and yaw rate over `duration_s` of driving with `twist`, after 2 s to settle.
struct Measured {
  double speed_mps;
  double yaw_rate_radps;
  double min_up_z;  ///< smallest z of the vehicle's up axis seen (1 = level)
};
Measured Drive(World& world, const robot::TwistCommand& twist, double duration_s) {
  world.PlaceVehicle(0, 0, 0);
  world.SetTwist(twist);
  world.StepFor(2'000'000'000);
  const Pose3 start = world.T_world_vehicle();
  double heading_change = 0.0;
  double previous_yaw = YawOf(start);
  double distance = 0.0;
  Eigen::Vector3d previous_position = start.translation();
  double min_up = 1.0;
  const auto ticks = static_cast<int>(duration_s * 100);
  for (int i = 0; i < ticks; ++i) {
    world.StepFor(10'000'000);
    const Pose3 T = world.T_world_vehicle();
    const double yaw = YawOf(T);
    heading_change += std::remainder(yaw - previous_yaw, 2 * std::numbers::pi);
    previous_yaw = yaw;
    distance += (T.translation() - previous_position).head<2>().norm();
    previous_position = T.translation();
    min_up = std::min(min_up, T.linear()(2, 2));
  }
  return {distance / duration_s, heading_change / duration_s, min_up};
}

TEST_F(WorldTest, TimeIsIntegerNanosecondsOfFixedSteps) {
  World& world = MakeWorld();
  world.PlaceVehicle(0, 0, 0);
  EXPECT_EQ(world.t_ns(), 0);
  for (int i = 0; i < 1000; ++i) world.Step();
  EXPECT_EQ(world.t_ns(), 2'000'000'000);
  world.StepFor(1'000'000'001);  // whole steps only
  EXPECT_EQ(world.t_ns(), 3'000'000'000);
}

TEST_F(WorldTest, VehicleRestsLevelOnItsWheels) {
  World& world = MakeWorld();
  world.PlaceVehicle(3.0, -2.0, 0.5, 2.0);
  const Pose3 T = world.T_world_vehicle();
  EXPECT_NEAR(T.translation().x(), 3.0, 0.02);
  EXPECT_NEAR(T.translation().y(), -2.0, 0.02);
  // Wheel axles at wheel-radius height, within the tyres' contact compliance.
  EXPECT_NEAR(T.translation().z(), world.config().grizzly.wheel_radius_m, 0.02);
  EXPECT_NEAR(YawOf(T), 0.5, 0.01);
  EXPECT_GT(T.linear()(2, 2), std::cos(1.0 * std::numbers::pi / 180));
}

TEST_F(WorldTest, StandsStillWithoutCreep) {
  World& world = MakeWorld();
  world.PlaceVehicle(0, 0, 0, 1.0);
  const Pose3 before = world.T_world_vehicle();
  world.StepFor(10'000'000'000);
  const Pose3 after = world.T_world_vehicle();
  EXPECT_LT((after.translation() - before.translation()).norm(), 0.005);
  EXPECT_LT(std::abs(YawOf(after) - YawOf(before)), 0.002);
}

TEST_F(WorldTest, SkidSteerFollowsTheCommandedTwist) {
  World& world = MakeWorld();
  const robot::TwistCommand command{.linear_mps = 0.8, .angular_radps = 0.3};
  const Measured m = Drive(world, command, 10.0);
  std::cout << "commanded v 0.8 m/s, omega 0.3 rad/s; measured v " << m.speed_mps << " m/s, omega "
            << m.yaw_rate_radps << " rad/s\n";
  EXPECT_NEAR(m.speed_mps, command.linear_mps, 0.05 * command.linear_mps);
  EXPECT_NEAR(m.yaw_rate_radps, command.angular_radps, 0.10 * command.angular_radps);
}

TEST_F(WorldTest, WheelEncodersFollowTheCommandAndDeadReckonTheDrive) {
  World& world = MakeWorld();
  const robot::GrizzlyParams& params = world.config().grizzly;
  const robot::TwistCommand command{.linear_mps = 0.8, .angular_radps = 0.3};
  world.PlaceVehicle(0, 0, 0);
  world.SetTwist(command);
  world.StepFor(2'000'000'000);
  // The encoders read the wheels as the motors drive them: the twist they imply is the commanded
  // one, within the skid-steer calibration (the scrub drags the inner front wheel off its speed).
  const robot::TwistCommand read = robot::SkidSteerTwist(world.WheelSpeeds(), params);
  EXPECT_NEAR(read.linear_mps, command.linear_mps, 0.05 * command.linear_mps);
  EXPECT_NEAR(read.angular_radps, command.angular_radps, 0.15 * command.angular_radps);
  EXPECT_GT(world.WheelSpeeds().rear_right, world.WheelSpeeds().rear_left);  // turning left

  // Dead reckoning over 5 s of the turn: within the calibration's 15% of the true turn, and
  // within 5% of the distance (the tyres slip little along their rolling direction).
  const Pose3 start = world.T_world_vehicle();
  robot::WheelOdometry odometry(params);
  // The same with the heading from a gyro at the body's yaw rate.
  robot::WheelOdometry with_gyro(params);
  robot::Gyro gyro({});
  const double step_s = world.config().timestep_ns * 1e-9;
  const std::int64_t steps = 5'000'000'000 / world.config().timestep_ns;
  for (std::int64_t i = 0; i < steps; ++i) {
    world.Step();
    odometry.Add(world.WheelSpeeds(), step_s);
    with_gyro.Add(world.WheelSpeeds(), step_s,
                  gyro.Measure(world.VehicleTwist().angular_radps, step_s));
  }
  const Pose3 truth = start.inverse() * world.T_world_vehicle();
  const Pose3 dead_reckoned = odometry.TakeMotion();
  EXPECT_NEAR(YawOf(dead_reckoned), YawOf(truth), 0.15 * std::abs(YawOf(truth)));
  EXPECT_NEAR(dead_reckoned.translation().head<2>().norm(), truth.translation().head<2>().norm(),
              0.05 * truth.translation().head<2>().norm());
  // With the gyro the turn is within 1% (its bias and noise over 5 s: under 0.1 deg), the
  // distance within 5%. (Neither knows the sideways slip of a skid-steer turn: the vehicle
  // frame's chord points some 5 deg outside the odometry's.)
  const Pose3 gyro_reckoned = with_gyro.TakeMotion();
  EXPECT_NEAR(YawOf(gyro_reckoned), YawOf(truth), 0.01 * std::abs(YawOf(truth)));
  EXPECT_NEAR(gyro_reckoned.translation().head<2>().norm(), truth.translation().head<2>().norm(),
              0.05 * truth.translation().head<2>().norm());
}

TEST_F(WorldTest, StaysUprightOverTwentyMetres) {
  World& world = MakeWorld();
  const Measured m = Drive(world, {.linear_mps = 0.8, .angular_radps = 0.3}, 30.0);
  ASSERT_GT(m.speed_mps * 30.0, 20.0);
  EXPECT_GT(m.min_up_z, std::cos(3.0 * std::numbers::pi / 180)) << "tilted more than 3 degrees";
}

TEST_F(WorldTest, EffectiveTrackFactorMatchesTheSimulation) {
  // Calibration: driving with the configured factor, the factor implied by the measured yaw rate
  // (configured * commanded / measured) is the one the simulated skid steer really has. Over the
  // path tracker's working range it must agree with the configured one within 15%: the simulated
  // tyres' lateral scrub is not linear, so the implied factor falls from ~3.75 at 0.15 rad/s to
  // ~3.0 at 0.45 rad/s (README: skid-steer calibration).
  World& world = MakeWorld();
  const double configured = world.config().grizzly.effective_track_factor;
  for (const double v : {0.5, 0.8}) {
    for (const double omega : {0.15, 0.3, 0.45}) {
      const Measured m = Drive(world, {.linear_mps = v, .angular_radps = omega}, 6.0);
      const double implied = configured * omega / m.yaw_rate_radps;
      std::cout << "v " << v << " omega " << omega << ": measured " << m.yaw_rate_radps
                << " rad/s -> factor " << implied << "\n";
      EXPECT_NEAR(implied, configured, 0.15 * configured);
    }
  }
}

TEST(WorldErrors, RejectsMalformedModel) {
  scenes::GeneratedWorld bad = FlatWorld(TestDir(), "    <geom type=\"box\" size=\"1\"/>\n");
  EXPECT_THROW(World(bad, {}), InputError);
  bad = FlatWorld(TestDir(), "    <geom type=\"nonsense\"/>\n");
  try {
    World world(bad, {});
    FAIL() << "accepted a bad geom type";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flat_grizzly.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vtrb::sim
