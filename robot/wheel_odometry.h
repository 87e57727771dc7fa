#pragma once

#include <optional>

#include "robot/grizzly.h"
#include "robot/pose.h"

namespace vtrb::robot {

/// Dead reckoning from the wheel encoders: the skid-steer twist of the measured wheel speeds
/// (SkidSteerTwist, with the calibrated effective track) integrated on the plane. It knows nothing
/// of slip beyond that calibration, so it drifts, but it follows the vehicle's own turns where
/// the cameras see nothing (VisualOdometry predicts with it on frames it cannot track).
class WheelOdometry {
 public:
  explicit WheelOdometry(const GrizzlyParams& params) : params_(params) {}

  /// Adds `dt_s` seconds (> 0) driven at the wheel speeds `wheels`. With `yaw_rate_radps` (a
  /// gyro's), the heading follows it instead of the wheels' difference, which slip corrupts.
  void Add(const WheelSpeeds& wheels, double dt_s,
           std::optional<double> yaw_rate_radps = std::nullopt);
  /// The planar motion since the last call (or construction), in the vehicle frame of then:
  /// T_then_now. Restarts the integration from here.
  Pose3 TakeMotion();

 private:
  GrizzlyParams params_;
  double x_m_ = 0.0;
  double y_m_ = 0.0;
  double yaw_rad_ = 0.0;
};

}  // namespace vtrb::robot
