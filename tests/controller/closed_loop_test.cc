// Closed-loop tests of both trackers on a simulated unicycle (ideal, or with first-order actuator
// lag; commands held for a control period): a straight line, a circle of radius 5 m and a curvy
// path (a loop with 90 deg corners rounded at 3 m, then an S), from 0.3 m / 10 deg off the path.

#include "tests/controller/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "controller/tracker_factory.h"

namespace vtrb::controller {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kConvergedAfterM = 5.0;  ///< RMSE counts from this progress on

struct Case {
  const char* tracker;
  const char* path;
  double lag_s;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.tracker << " on " << c.path << ", lag " << c.lag_s << " s";
}

std::vector<Eigen::Vector2d> PathNamed(const std::string& name) {
  if (name == "straight") return testing::StraightPath();
  if (name == "circle") return testing::CirclePath();
  return testing::CurvyPath();
}

class ClosedLoop : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedLoop, FollowsStaysWithinLimitsAndStopsAtTheEnd) {
  const Case c = GetParam();
  const bool mpc = std::string(c.tracker) == "mpc";
  const TrackerConfig config;
  const std::unique_ptr<PathTracker> tracker = MakeTracker(c.tracker, config);
  const testing::RunResult run =
      testing::RunClosedLoop(*tracker, PathNamed(c.path), 0.3, 10 * kDeg, {.lag_s = c.lag_s});

  // Tracking after convergence.
  const double rmse = testing::LateralRmse(run, kConvergedAfterM);
  double worst = 0.0;
  for (const testing::Sample& s : run.samples) {
    if (s.progress_m >= kConvergedAfterM) worst = std::max(worst, std::abs(s.lateral_m));
  }
  std::printf("%-9s %-8s lag %.2f s: RMSE %.4f m, max %.4f m, stop %+.4f m, %.1f s\n", c.tracker,
              c.path, c.lag_s, rmse, worst, run.final_remaining_m, run.samples.back().t_s);
  RecordProperty("rmse_m", std::to_string(rmse));
  EXPECT_LE(rmse, mpc ? 0.005 : 0.015);
  EXPECT_LE(worst, mpc ? 0.012 : 0.04);

  // Limits on every command: speed, yaw rate, and their changes per period.
  const double period = 1.0 / tracker->rate_hz();
  const double max_speed = mpc ? config.mpc.speed.max_speed_mps : config.geometric.speed_mps;
  const double max_dv =
      period * (mpc ? config.mpc.max_linear_accel_mps2 : config.geometric.max_accel_mps2);
  robot::TwistCommand previous;
  for (const testing::Sample& s : run.samples) {
    ASSERT_GE(s.command.linear_mps, 0.0);
    ASSERT_LE(s.command.linear_mps, max_speed + 1e-12);
    ASSERT_LE(std::abs(s.command.angular_radps), 2.0 + 1e-12);
    ASSERT_LE(std::abs(s.command.linear_mps - previous.linear_mps), max_dv + 1e-12);
    if (mpc) {
      ASSERT_LE(std::abs(s.command.angular_radps - previous.angular_radps),
                period * config.mpc.max_angular_accel_radps2 + 1e-12);
    }
    previous = s.command;
  }

  // A smooth stop at the end: the speed only falls over the last metre, and the vehicle rests
  // within a few centimetres of the end.
  EXPECT_TRUE(run.stopped);
  const double length = TaughtPath(PathNamed(c.path), {}).length_m();
  double last_speed = 1e9;
  for (const testing::Sample& s : run.samples) {
    if (length - s.progress_m > 1.0) continue;
    EXPECT_LE(s.command.linear_mps, last_speed + 1e-9) << "at " << s.t_s << " s";
    last_speed = s.command.linear_mps;
  }
  EXPECT_LT(std::abs(run.final_remaining_m), 0.04);
}

INSTANTIATE_TEST_SUITE_P(
    Paths, ClosedLoop,
    ::testing::Values(Case{"geometric", "straight", 0.0}, Case{"geometric", "circle", 0.0},
                      Case{"geometric", "curvy", 0.0}, Case{"geometric", "straight", 0.1},
                      Case{"geometric", "circle", 0.1}, Case{"geometric", "curvy", 0.1},
                      Case{"mpc", "straight", 0.0}, Case{"mpc", "circle", 0.0},
                      Case{"mpc", "curvy", 0.0}, Case{"mpc", "straight", 0.1},
                      Case{"mpc", "circle", 0.1}, Case{"mpc", "curvy", 0.1}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::string(info.param.tracker) + "_" + info.param.path +
             (info.param.lag_s > 0 ? "_lag" : "_ideal");
    });

TEST(ClosedLoopWithPoseNoise, BothTrackersStayWithinACentimetreOrTwo) {
  // Estimated pose with 2 cm / 0.57 deg white noise (seed fixed), actuator lag 0.1 s.
  for (const char* type : {"geometric", "mpc"}) {
    const std::unique_ptr<PathTracker> tracker = MakeTracker(type, TrackerConfig{});
    const testing::RunResult run = testing::RunClosedLoop(
        *tracker, testing::CurvyPath(), 0.3, 10 * kDeg,
        {.lag_s = 0.1, .pose_noise_m = 0.02, .yaw_noise_rad = 0.01, .seed = 11});
    const double rmse = testing::LateralRmse(run, kConvergedAfterM);
    std::printf("%-9s curvy, pose noise 2 cm: RMSE %.4f m\n", type, rmse);
    EXPECT_LT(rmse, 0.015) << type;
    EXPECT_TRUE(run.stopped) << type;
  }
}

}  // namespace
}  // namespace vtrb::controller
