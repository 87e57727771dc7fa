#include "robot/wheel_odometry.h"

#include <cmath>

#include "robot/util/check.h"

namespace vtrb::robot {

void WheelOdometry::Add(const WheelSpeeds& wheels, double dt_s,
                        std::optional<double> yaw_rate_radps) {
  VTRB_CHECK(dt_s > 0.0);
  TwistCommand twist = SkidSteerTwist(wheels, params_);
  if (yaw_rate_radps) twist.angular_radps = *yaw_rate_radps;
  // Midpoint rule on the heading (second-order accurate; the chord of a step's arc is shorter
  // than v dt by a relative (omega dt)^2 / 24, 1e-8 at the physics step).
  const double mid_yaw = yaw_rad_ + 0.5 * twist.angular_radps * dt_s;
  x_m_ += twist.linear_mps * dt_s * std::cos(mid_yaw);
  y_m_ += twist.linear_mps * dt_s * std::sin(mid_yaw);
  yaw_rad_ += twist.angular_radps * dt_s;
}

Pose3 WheelOdometry::TakeMotion() {
  const Pose3 motion = PlanarPose(x_m_, y_m_, yaw_rad_);
  x_m_ = y_m_ = yaw_rad_ = 0.0;
  return motion;
}

}  // namespace vtrb::robot
