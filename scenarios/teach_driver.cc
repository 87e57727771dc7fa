#include "scenarios/teach_driver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot/util/hash.h"
#include "robot/util/input_error.h"

namespace vtrb::scenarios {
namespace {}  // namespace

TeachDriver::TeachDriver(const scenes::Route& route, const Config& config)
    : route_(route), config_(config) {
  auto check = [](bool ok, const char* field, const char* allowed) {
    if (!ok) throw InputError(std::string("teach driver: ") + field + " must be " + allowed);
  };
  check(config.speed_mps > 0 && config.speed_mps <= 3, "speed_mps", "in (0, 3] m/s");
  check(config.lookahead_m >= 0.3 && config.lookahead_m <= 10, "lookahead_m", "in [0.3, 10] m");
  check(config.wander_m >= 0 && config.wander_m <= 1, "wander_m", "in [0, 1] m");
  check(config.wander_period_m >= 1, "wander_period_m", ">= 1 m");
  check(config.speed_variation >= 0 && config.speed_variation < 0.5, "speed_variation",
        "in [0, 0.5)");
  check(config.max_yaw_rate_radps > 0, "max_yaw_rate_radps", "> 0");
  check(config.max_accel_mps2 > 0, "max_accel_mps2", "> 0");
  check(config.curve_slowdown > 0 && config.curve_slowdown <= 1, "curve_slowdown", "in (0, 1]");
}

double TeachDriver::Wander(double s, int channel) const {
  // Value noise over distance: seeded values at knots wander_period_m apart, smoothly joined.
  const double t = s / config_.wander_period_m;
  const double k = std::floor(t);
  auto knot = [&](double i) {
    const std::uint64_t h = Mix64(config_.seed * 0x9E3779B97F4A7C15ULL +
                                  static_cast<std::uint64_t>(i) * 31 + channel * 1000003ULL);
    return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  };
  const double f = t - k;
  const double smooth = f * f * (3.0 - 2.0 * f);
  return knot(k) + (knot(k + 1) - knot(k)) * smooth;
}

robot::TwistCommand TeachDriver::Update(const Pose3& T_world_vehicle, double dt_s) {
  const Eigen::Vector2d position = T_world_vehicle.translation().head<2>();
  const double yaw = YawOf(T_world_vehicle);

  // Progress: the nearest route point within a few metres ahead of the last progress (a local
  // search, so that a loop's end is not mistaken for its start).
  double best_s = progress_m_;
  double best_d = 1e18;
  for (double s = progress_m_; s <= std::min(route_.Length(), progress_m_ + 4.0); s += 0.05) {
    const double d = (route_.PointAt(s) - position).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best_s = s;
    }
  }
  progress_m_ = best_s;
  const double remaining = route_.Length() - progress_m_;
  if (remaining < config_.stop_tolerance_m) finished_ = true;
  if (finished_) {
    speed_mps_ = 0.0;
    return {};
  }

  // The target: a point a look-ahead ahead on the route, shifted sideways by the wander.
  const double target_s = std::min(route_.Length(), progress_m_ + config_.lookahead_m);
  const double heading = route_.HeadingAt(target_s);
  const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
  const Eigen::Vector2d target =
      route_.PointAt(target_s) + config_.wander_m * Wander(target_s, 0) * left;
  const Eigen::Vector2d d = target - position;
  const double x = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
  const double y = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();

  // Speed: cruise with a small variation, slower in curves, ramping down to stop at the end.
  double curvature = 0.0;
  for (double s = progress_m_; s <= std::min(route_.Length(), progress_m_ + 3.0); s += 0.5) {
    curvature = std::max(curvature, std::abs(route_.CurvatureAt(s)));
  }
  const double curve_factor = 1.0 - (1.0 - config_.curve_slowdown) * std::min(1.0, curvature * 2.5);
  double wanted =
      config_.speed_mps * (1.0 + config_.speed_variation * Wander(progress_m_, 1)) * curve_factor;
  wanted = std::min(wanted, std::sqrt(2.0 * 0.5 * config_.max_accel_mps2 * remaining) + 0.05);
  const double step = config_.max_accel_mps2 * dt_s;
  speed_mps_ = std::clamp(wanted, speed_mps_ - step, speed_mps_ + step);

  // Pure pursuit: the arc through the target; a target behind turns on the spot.
  const double distance_sq = std::max(d.squaredNorm(), 1e-6);
  double omega = 2.0 * y / distance_sq * speed_mps_;
  if (x < 0.0) omega = std::copysign(config_.max_yaw_rate_radps, y);
  omega = std::clamp(omega, -config_.max_yaw_rate_radps, config_.max_yaw_rate_radps);
  return {.linear_mps = x < 0.0 ? 0.0 : speed_mps_, .angular_radps = omega};
}

}  // namespace vtrb::scenarios
