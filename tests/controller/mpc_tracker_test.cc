#include "controller/mpc_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot/util/input_error.h"
#include "tests/controller/closed_loop.h"

namespace vtrb::controller {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// A local path along +x from the vehicle, every 0.1 m for 5 m (or to its end).
LocalPath StraightAhead(double lateral_offset_m = 0.0, double distance_to_end_m = 100.0) {
  LocalPath path;
  path.distance_to_end_m = distance_to_end_m;
  for (double s = 0.0; s <= std::min(5.0, distance_to_end_m) + 1e-9; s += 0.1) {
    path.points.push_back({.x_m = s, .y_m = -lateral_offset_m});
  }
  return path;
}

TEST(UnicycleRollout, SensitivitiesMatchNumericDerivatives) {
  // A turning, accelerating plan over the default horizon's steps.
  const std::vector<double> dt{0.1, 0.15, 0.15, 0.15, 0.15, 0.15};
  Eigen::MatrixX2d commands(6, 2);
  commands << 0.2, 0.5, 0.4, 1.0, 0.6, -0.3, 0.8, -1.2, 0.7, 2.0, 0.5, 0.1;
  const UnicycleRollout rollout = RollOut(commands, dt);
  const double h = 1e-6;
  for (int j = 0; j < 12; ++j) {
    Eigen::MatrixX2d plus = commands, minus = commands;
    plus(j / 2, j % 2) += h;
    minus(j / 2, j % 2) -= h;
    const UnicycleRollout a = RollOut(plus, dt), b = RollOut(minus, dt);
    for (int k = 0; k <= 6; ++k) {
      const Eigen::Vector3d numeric = (a.states[k] - b.states[k]) / (2 * h);
      EXPECT_LT((rollout.sensitivities[k].col(j) - numeric).lpNorm<Eigen::Infinity>(), 1e-7)
          << "state " << k << ", command " << j << "\nanalytic "
          << rollout.sensitivities[k].col(j).transpose() << "\nnumeric  " << numeric.transpose();
    }
  }
  // The model itself: one step of a turn lands on the chord at the midpoint heading.
  Eigen::MatrixX2d turn(1, 2);
  turn << 1.0, 1.0;
  const Eigen::Vector3d end = RollOut(turn, {0.5}).states[1];
  EXPECT_NEAR(end.x(), 0.5 * std::cos(0.25), 1e-12);
  EXPECT_NEAR(end.y(), 0.5 * std::sin(0.25), 1e-12);
  EXPECT_NEAR(end.z(), 0.5, 1e-12);
}

TEST(MpcTracker, AcceleratesWithinTheLimitToTheScheduledSpeed) {
  MpcTracker tracker({});
  const double step = tracker.config().max_linear_accel_mps2 / tracker.config().rate_hz;
  double previous = 0.0;
  for (int k = 0; k < 20; ++k) {
    const robot::TwistCommand u = tracker.Update(StraightAhead());
    // At the limit from standstill, then easing onto the schedule's 0.8 m/s; never beyond.
    if (k < 4) {
      EXPECT_NEAR(u.linear_mps, previous + step, 1e-6) << "period " << k;
    }
    EXPECT_GE(u.linear_mps, previous - 1e-9) << "period " << k;
    EXPECT_LE(u.linear_mps, previous + step + 1e-12) << "period " << k;
    EXPECT_NEAR(u.angular_radps, 0.0, 1e-6);
    previous = u.linear_mps;
  }
  EXPECT_NEAR(previous, 0.8, 1e-3);
  // The plan: N commands and N + 1 states along the path.
  const MpcTracker::Plan& plan = tracker.plan();
  EXPECT_EQ(plan.commands.rows(), tracker.config().horizon_steps);
  ASSERT_EQ(plan.states.size(), static_cast<size_t>(tracker.config().horizon_steps + 1));
  EXPECT_NEAR(plan.states.back().x(), 0.8 * (0.1 + 8 * 0.15), 1e-3);
  EXPECT_TRUE(plan.converged);
}

TEST(MpcTracker, TurnsTowardsThePathAndIsDeterministic) {
  MpcTracker a({}), b({});
  for (int k = 0; k < 10; ++k) {
    const LocalPath path = StraightAhead(0.5);  // the vehicle is 0.5 m left of the path
    const robot::TwistCommand ua = a.Update(path);
    const robot::TwistCommand ub = b.Update(path);
    EXPECT_EQ(ua.linear_mps, ub.linear_mps);  // bit for bit
    EXPECT_EQ(ua.angular_radps, ub.angular_radps);
    if (k > 2) {
      EXPECT_LT(ua.angular_radps, -0.05) << "not turning right towards the path";
    }
  }
}

TEST(MpcTracker, StopsAtTheEndAndWithoutAPath) {
  MpcTracker tracker({});
  for (int k = 0; k < 20; ++k) tracker.Update(StraightAhead());
  // At the end: ramps down at the limit, no turning, then rests.
  double previous = tracker.Update(StraightAhead(0.0, 0.005)).linear_mps;
  EXPECT_TRUE(tracker.plan().stopping);
  for (int k = 0; k < 10; ++k) {
    const robot::TwistCommand u = tracker.Update(StraightAhead(0.0, 0.005));
    EXPECT_NEAR(u.linear_mps, std::max(previous - 0.1, 0.0), 1e-12);
    previous = u.linear_mps;
  }
  EXPECT_EQ(previous, 0.0);
  // No path: the same.
  tracker.Reset();
  const robot::TwistCommand none = tracker.Update(LocalPath{});
  EXPECT_EQ(none.linear_mps, 0.0);
  EXPECT_EQ(none.angular_radps, 0.0);
}

TEST(MpcTracker, RecoversFromLargeInitialErrorsWithinTheLimits) {
  // 1 m and 30 deg off, either side, on the curvy path, with actuator lag.
  for (double side : {1.0, -1.0}) {
    MpcTracker tracker({});
    const testing::RunResult run = testing::RunClosedLoop(tracker, testing::CurvyPath(), side * 1.0,
                                                          side * 30 * kDeg, {.lag_s = 0.1});
    EXPECT_TRUE(run.stopped);
    double worst_after_3m = 0.0;
    for (const testing::Sample& s : run.samples) {
      if (s.progress_m > 3.0) worst_after_3m = std::max(worst_after_3m, std::abs(s.lateral_m));
      ASSERT_LE(std::abs(s.command.angular_radps), 2.0 + 1e-12);
      ASSERT_GE(s.command.linear_mps, 0.0);
      ASSERT_LE(s.command.linear_mps, 0.8 + 1e-12);
    }
    EXPECT_LT(worst_after_3m, 0.02) << "side " << side;
    EXPECT_LT(testing::LateralRmse(run, 3.0), 0.005) << "side " << side;
  }
}

/// Passes Updates to an MpcTracker and keeps every plan it made, with the command before it.
class PlanRecorder final : public PathTracker {
 public:
  explicit PlanRecorder(MpcTracker& tracker) : tracker_(tracker) {}
  robot::TwistCommand Update(const LocalPath& path) override {
    const robot::TwistCommand command = tracker_.Update(path);
    if (!tracker_.plan().stopping) plans.push_back({tracker_.plan(), previous_});
    previous_ = command;
    return command;
  }
  void Reset() override { tracker_.Reset(); }
  double rate_hz() const override { return tracker_.rate_hz(); }

  struct Planned {
    MpcTracker::Plan plan;
    robot::TwistCommand before;  ///< the command of the period before the plan
  };
  std::vector<Planned> plans;

 private:
  MpcTracker& tracker_;
  robot::TwistCommand previous_;
};

/// Every plan's commands within the box and rate limits of `config`, to `tolerance` (the QP's
/// accuracy); returns how many plans had a command at a limit (within 1e-3), so that a test sees
/// the limits were reached.
int ExpectPlansWithinLimits(const std::vector<PlanRecorder::Planned>& plans,
                            const MpcTracker::Config& config, double tolerance) {
  int at_a_limit = 0;
  for (std::size_t p = 0; p < plans.size(); ++p) {
    const Eigen::MatrixX2d& u = plans[p].plan.commands;
    EXPECT_EQ(u.rows(), config.horizon_steps);
    bool limited = false;
    for (int k = 0; k < u.rows(); ++k) {
      const double dt = k == 0 ? 1.0 / config.rate_hz : config.step_s;
      const double v_before = k == 0 ? plans[p].before.linear_mps : u(k - 1, 0);
      const double w_before = k == 0 ? plans[p].before.angular_radps : u(k - 1, 1);
      EXPECT_GE(u(k, 0), config.min_speed_mps - tolerance) << "plan " << p << " step " << k;
      EXPECT_LE(u(k, 0), config.speed.max_speed_mps + tolerance) << "plan " << p << " step " << k;
      EXPECT_LE(std::abs(u(k, 1)), config.max_angular_radps + tolerance) << "plan " << p;
      EXPECT_LE(std::abs(u(k, 0) - v_before), config.max_linear_accel_mps2 * dt + tolerance)
          << "plan " << p << " step " << k;
      EXPECT_LE(std::abs(u(k, 1) - w_before), config.max_angular_accel_radps2 * dt + tolerance)
          << "plan " << p << " step " << k;
      limited = limited || std::abs(u(k, 1)) > config.max_angular_radps - 1e-3 ||
                std::abs(u(k, 0) - v_before) > config.max_linear_accel_mps2 * dt - 1e-3 ||
                std::abs(u(k, 1) - w_before) > config.max_angular_accel_radps2 * dt - 1e-3;
    }
    at_a_limit += limited ? 1 : 0;
  }
  return at_a_limit;
}

TEST(MpcTracker, EveryPlannedHorizonKeepsTheLimitsItWasGiven) {
  // A start 1 m off and 30 deg turned on the curvy path, tight limits on the turn rate and on the
  // accelerations, and reversing allowed down to -0.1 m/s: the QP's plans (not only the clamped
  // first command) stay inside them, and some press against them.
  MpcTracker::Config config;
  config.min_speed_mps = -0.1;
  config.max_angular_radps = 0.8;
  config.max_linear_accel_mps2 = 0.5;
  config.max_angular_accel_radps2 = 1.5;
  config.speed.planned_decel_mps2 = 0.4;
  MpcTracker tracker(config);
  PlanRecorder recorder(tracker);
  const testing::RunResult run =
      testing::RunClosedLoop(recorder, testing::CurvyPath(), 1.0, 30 * kDeg, {.lag_s = 0.1});
  ASSERT_GT(recorder.plans.size(), 50u);
  int converged = 0;
  for (const auto& planned : recorder.plans) converged += planned.plan.converged ? 1 : 0;
  EXPECT_GT(converged, static_cast<int>(recorder.plans.size()) / 2);
  EXPECT_GT(ExpectPlansWithinLimits(recorder.plans, config, 1e-3), 5);
  for (const testing::Sample& s : run.samples) EXPECT_GE(s.command.linear_mps, -0.1 - 1e-12);
  EXPECT_TRUE(run.stopped);

  // A minimum speed above 0 would forbid the stop at the end: the config refuses it.
  config.min_speed_mps = 0.2;
  try {
    MpcTracker refused(config);
    ADD_FAILURE() << "min_speed_mps 0.2 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min_speed_mps"), std::string::npos) << e.what();
  }
}

TEST(MpcTracker, AQpThatDoesNotConvergeSaysSoAndItsCommandsStayWithinTheLimits) {
  // One ADMM iteration per QP cannot meet the tolerance: the plan says it did not converge, and
  // the clamped commands still keep every limit.
  MpcTracker::Config config;
  config.qp.max_iterations = 1;
  MpcTracker tracker(config);
  PlanRecorder recorder(tracker);
  const testing::RunResult run =
      testing::RunClosedLoop(recorder, testing::CurvyPath(), 0.5, 20 * kDeg, {.lag_s = 0.1}, 20.0);
  ASSERT_FALSE(recorder.plans.empty());
  for (const auto& planned : recorder.plans) EXPECT_FALSE(planned.plan.converged);
  robot::TwistCommand previous;
  const double period = 1.0 / config.rate_hz;
  for (const testing::Sample& s : run.samples) {
    EXPECT_GE(s.command.linear_mps, 0.0);
    EXPECT_LE(s.command.linear_mps, config.speed.max_speed_mps + 1e-12);
    EXPECT_LE(std::abs(s.command.angular_radps), config.max_angular_radps + 1e-12);
    EXPECT_LE(std::abs(s.command.linear_mps - previous.linear_mps),
              config.max_linear_accel_mps2 * period + 1e-12);
    EXPECT_LE(std::abs(s.command.angular_radps - previous.angular_radps),
              config.max_angular_accel_radps2 * period + 1e-12);
    previous = s.command;
  }
}

TEST(MpcTracker, SpeedScheduleSlowsInTightCurves) {
  // The curvy path's corners are 3 m in radius (1/3 1/m, above the last bound of 0.25 1/m).
  MpcTracker tracker({});
  const testing::RunResult run =
      testing::RunClosedLoop(tracker, testing::CurvyPath(), 0.3, 10 * kDeg, {.lag_s = 0.1});
  const TaughtPath path(testing::CurvyPath(), {});
  double fastest_in_corner = 0.0, fastest_on_straight = 0.0;
  for (const testing::Sample& s : run.samples) {
    const double curvature = std::abs(path.At(s.progress_m).curvature_per_m);
    if (curvature > 0.3) fastest_in_corner = std::max(fastest_in_corner, s.command.linear_mps);
    if (curvature < 1e-6) fastest_on_straight = std::max(fastest_on_straight, s.command.linear_mps);
  }
  EXPECT_LE(fastest_in_corner, 0.6 + 1e-9);
  EXPECT_NEAR(fastest_on_straight, 0.8, 1e-9);
}

TEST(MpcTracker, RejectsBadConfigNamingTheField) {
  const auto field_of = [](const MpcTracker::Config& config) -> std::string {
    try {
      MpcTracker tracker(config);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  MpcTracker::Config config;
  config.horizon_steps = 1;
  EXPECT_NE(field_of(config).find("'horizon_steps'"), std::string::npos);
  config = {};
  config.max_angular_radps = 0.0;
  EXPECT_NE(field_of(config).find("'max_angular_radps'"), std::string::npos);
  config = {};
  config.speed.speeds_mps.pop_back();
  EXPECT_NE(field_of(config).find("'speed.speeds_mps'"), std::string::npos);
  config = {};
  config.speed.planned_decel_mps2 = 2.0;  // above max_linear_accel_mps2
  EXPECT_NE(field_of(config).find("'speed.planned_decel_mps2'"), std::string::npos);
  config = {};
  config.qp.tolerance = 0.0;
  EXPECT_NE(field_of(config).find("'tolerance'"), std::string::npos);
  config = {};
  EXPECT_EQ(field_of(config), "");
}

}  // namespace
}  // namespace vtrb::controller
