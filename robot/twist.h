#pragma once

namespace vtrb::robot {

/// Velocity command for the vehicle, in the vehicle frame (x forward, z up).
struct TwistCommand {
  double linear_mps = 0.0;     ///< forward speed, metres per second
  double angular_radps = 0.0;  ///< yaw rate, radians per second, counter-clockwise positive
};

}  // namespace vtrb::robot
