#pragma once

#include "robot/twist.h"

namespace vtrb::controller {

/// Where the vehicle is relative to the taught path, from the estimator (never from ground truth).
struct PathError {
  double lateral_m = 0.0;    ///< signed distance from the path, metres, positive to the path's left
  double heading_rad = 0.0;  ///< vehicle heading minus path heading, radians, counter-clockwise
  double curvature_per_m =
      0.0;  ///< path curvature at the closest point, 1/m, positive turning left
};

/// Geometric path tracker (the baseline): feed-forward on the path's curvature plus feedback on the
/// lateral and heading errors, with limits on speed, yaw rate and acceleration. Runs at a fixed
/// rate.
class GeometricTracker {
 public:
  struct Config {
    double speed_mps = 0.8;     ///< cruise speed
    double lateral_gain = 1.2;  ///< yaw rate per (metre of lateral error x m/s of speed), 1/m^2
    double heading_gain = 2.0;  ///< yaw rate per radian of heading error, 1/s
    double max_yaw_rate_radps = 2.0;
    double max_accel_mps2 = 0.5;  ///< limit on the change of speed
    double rate_hz = 10.0;
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit GeometricTracker(const Config& config);

  /// The twist for this control period, given the current error to the path.
  robot::TwistCommand Update(const PathError& error);

  const Config& config() const { return config_; }

 private:
  Config config_;
  double speed_mps_ = 0.0;  ///< speed commanded at the previous period
};

}  // namespace vtrb::controller
