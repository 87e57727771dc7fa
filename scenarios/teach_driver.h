#pragma once

#include <cstdint>

#include "robot/pose.h"
#include "robot/twist.h"
#include "scenes/route.h"

namespace vtrb::scenarios {

/// The human who drives the robot along a world's route during teach: pure pursuit on ground
/// truth at the teach speed, with seeded, human-like variation (a slow lateral wander and small
/// speed changes), easing off in curves and stopping at the route's end.
class TeachDriver {
 public:
  struct Config {
    double speed_mps = 0.8;         ///< cruise speed
    double lookahead_m = 1.8;       ///< pure-pursuit look-ahead distance
    double wander_m = 0.05;         ///< amplitude of the lateral wander off the route
    double wander_period_m = 25.0;  ///< distance over which the wander changes
    double speed_variation = 0.05;  ///< relative amplitude of speed changes
    double max_yaw_rate_radps = 0.8;
    double max_accel_mps2 = 0.4;
    double curve_slowdown = 0.5;     ///< speed factor at curvature 1/2.5 m (linear in curvature)
    double stop_tolerance_m = 0.15;  ///< finished within this distance of the end
    std::uint64_t seed = 1;
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  TeachDriver(const scenes::Route& route, const Config& config);

  /// The twist for the next `dt_s`, from the vehicle's ground-truth pose (world frame).
  robot::TwistCommand Update(const Pose3& T_world_vehicle, double dt_s);

  /// Distance along the route reached so far, metres (never decreases).
  double progress_m() const { return progress_m_; }
  bool finished() const { return finished_; }

 private:
  /// Smooth seeded noise in [-1, 1] at `s` (distance along the route), one stream per `channel`.
  double Wander(double s, int channel) const;

  const scenes::Route& route_;
  Config config_;
  double progress_m_ = 0.0;
  double speed_mps_ = 0.0;
  bool finished_ = false;
};

}  // namespace vtrb::scenarios
