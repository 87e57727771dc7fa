#include "robot/wheel_odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "robot/gyro.h"
#include "robot/util/input_error.h"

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

TEST(WheelOdometry, HeadingFollowsTheGyroWhenGiven) {
  // Straight wheel speeds (as when the wheels slip through a turn), a gyro saying 0.4 rad/s:
  // the quarter circle of the wheels' 0.8 m/s.
  const GrizzlyParams params;
  WheelOdometry odometry(params);
  const WheelSpeeds straight = For({.linear_mps = 0.8, .angular_radps = 0.0}, params);
  const double duration_s = 0.5 * std::numbers::pi / 0.4;
  const int steps = static_cast<int>(std::round(duration_s / 0.002));
  for (int i = 0; i < steps; ++i) odometry.Add(straight, duration_s / steps, 0.4);
  const Pose3 quarter = odometry.TakeMotion();
  EXPECT_NEAR(quarter.translation().x(), 2.0, 1e-5);
  EXPECT_NEAR(quarter.translation().y(), 2.0, 1e-5);
  EXPECT_NEAR(YawOf(quarter), 0.5 * std::numbers::pi, 1e-9);
}

TEST(Gyro, BiasAndNoiseHaveTheirConfiguredSizeAndRepeatWithTheSeed) {
  // 100 seeds: the biases' deviation is the configured sigma (within the sampling error of 100
  // draws, about 7%, at 3 sigma: 21%).
  const Gyro::Config config;
  double sum_squares = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const double bias = Gyro({.seed = seed}).bias_radps();
    sum_squares += bias * bias;
  }
  EXPECT_NEAR(std::sqrt(sum_squares / 100), config.bias_sigma_radps,
              0.21 * config.bias_sigma_radps);

  // One gyro at rest, sampled every 2 ms: mean = its bias, deviation = density / sqrt(dt).
  Gyro gyro(config);
  const int samples = 40000;
  const double dt_s = 0.002;
  double sum = 0.0;
  double squares = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double rate = gyro.Measure(0.3, dt_s) - 0.3;
    sum += rate;
    squares += rate * rate;
  }
  const double mean = sum / samples;
  const double deviation = std::sqrt(squares / samples - mean * mean);
  const double sigma = config.noise_density_radps_per_sqrt_hz / std::sqrt(dt_s);
  EXPECT_NEAR(mean, gyro.bias_radps(), 4.0 * sigma / std::sqrt(samples));
  EXPECT_NEAR(deviation, sigma, 0.02 * sigma);

  // The same seed, the same readings; another seed, others.
  Gyro a({.seed = 5});
  Gyro b({.seed = 5});
  Gyro c({.seed = 6});
  EXPECT_EQ(a.Measure(0.1, dt_s), b.Measure(0.1, dt_s));
  EXPECT_NE(a.Measure(0.1, dt_s), c.Measure(0.1, dt_s));
  EXPECT_THROW(Gyro({.bias_sigma_radps = -1.0}), InputError);
  EXPECT_THROW(Gyro({.noise_density_radps_per_sqrt_hz = -1.0}), InputError);
}

}  // namespace
}  // namespace vtrb::robot
