#include "controller/path_tracker.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "robot/util/input_error.h"
#include "robot/util/name_value.h"

namespace vtrb::controller {
namespace {

void Require(bool ok, const char* field, const char* allowed) { CheckField(ok, field, allowed); }

}  // namespace

void GeometricTracker::Config::Validate() const {
  Require(speed_mps > 0 && speed_mps <= 5, "speed_mps", "in (0, 5] m/s");
  Require(lateral_gain >= 0 && lateral_gain <= 20, "lateral_gain", "in [0, 20]");
  Require(heading_gain >= 0 && heading_gain <= 20, "heading_gain", "in [0, 20]");
  Require(max_yaw_rate_radps > 0 && max_yaw_rate_radps <= 5, "max_yaw_rate_radps",
          "in (0, 5] rad/s");
  Require(max_accel_mps2 > 0 && max_accel_mps2 <= 10, "max_accel_mps2", "in (0, 10] m/s^2");
  Require(rate_hz >= 1 && rate_hz <= 1000, "rate_hz", "in [1, 1000] Hz");
  Require(stop_decel_mps2 > 0 && stop_decel_mps2 <= max_accel_mps2, "stop_decel_mps2",
          "in (0, max_accel_mps2] m/s^2");
  Require(stop_tolerance_m >= 0 && stop_tolerance_m <= 0.5, "stop_tolerance_m", "in [0, 0.5] m");
}

GeometricTracker::GeometricTracker(const Config& config) : config_(config) {
  try {
    config.Validate();
  } catch (const FieldError& e) {
    throw InputError(std::string("geometric tracker: ") + e.what());
  }
}

robot::TwistCommand GeometricTracker::Update(const PathError& error) {
  return Control(error, config_.speed_mps);
}

robot::TwistCommand GeometricTracker::Update(const LocalPath& path) {
  // No path: stop, holding the heading.
  if (path.points.empty()) return Control({}, 0.0);

  // Errors at the closest point; speed on the stop curve to the end.
  const LocalPathGeometry geometry(path);
  const VehicleOnPath at = LocateVehicle(geometry);
  double target = config_.speed_mps;
  if (at.remaining_m <= config_.stop_tolerance_m) {
    target = 0.0;
  } else {
    target = std::min(target, std::sqrt(2.0 * config_.stop_decel_mps2 * at.remaining_m));
  }
  return Control(at.error, target);
}

robot::TwistCommand GeometricTracker::Control(const PathError& error, double target_speed_mps) {
  // Speed ramps towards the target within the acceleration limit.
  const double step = config_.max_accel_mps2 / config_.rate_hz;
  speed_mps_ = std::clamp(target_speed_mps, speed_mps_ - step, speed_mps_ + step);

  // Yaw rate: follow the path's curvature, steer back towards it, align with it (not while
  // stopping: the vehicle does not turn on the spot at the end).
  const double feed_forward = speed_mps_ * error.curvature_per_m * std::cos(error.heading_rad);
  const double align =
      target_speed_mps > 0 ? config_.heading_gain * std::sin(error.heading_rad) : 0;
  const double feedback = -config_.lateral_gain * speed_mps_ * error.lateral_m - align;
  const double yaw_rate =
      std::clamp(feed_forward + feedback, -config_.max_yaw_rate_radps, config_.max_yaw_rate_radps);
  return {.linear_mps = speed_mps_, .angular_radps = yaw_rate};
}

}  // namespace vtrb::controller
