#pragma once

#include "controller/local_path.h"
#include "controller/tracker.h"
#include "robot/twist.h"

namespace vtrb::controller {

/// Geometric path tracker (the baseline): feed-forward on the path's curvature plus feedback on the
/// lateral and heading errors, with limits on speed, yaw rate and acceleration. Runs at a fixed
/// rate; on a LocalPath it slows down to stop at the path's end.
class GeometricTracker final : public PathTracker {
 public:
  struct Config {
    double speed_mps = 0.8;     ///< cruise speed
    double lateral_gain = 1.2;  ///< yaw rate per (metre of lateral error x m/s of speed), 1/m^2
    double heading_gain = 2.0;  ///< yaw rate per radian of heading error, 1/s
    double max_yaw_rate_radps = 2.0;
    double max_accel_mps2 = 0.5;  ///< limit on the change of speed
    double rate_hz = 10.0;
    double stop_decel_mps2 = 0.4;    ///< planned deceleration to the path's end (<= max_accel)
    double stop_tolerance_m = 0.01;  ///< stopped at the end when closer than this

    bool operator==(const Config&) const = default;

    /// Throws vtrb::FieldError (an InputError) naming the field when a value is out of range.
    void Validate() const;
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit GeometricTracker(const Config& config);

  /// The twist for this control period from the local path ahead (errors at its closest point).
  robot::TwistCommand Update(const LocalPath& path) override;

  /// The twist for this control period, given the current error to the path (no path end).
  robot::TwistCommand Update(const PathError& error);

  void Reset() override { speed_mps_ = 0.0; }
  double rate_hz() const override { return config_.rate_hz; }
  const Config& config() const { return config_; }

 private:
  /// The control law with a speed target (cruise, or less near the end).
  robot::TwistCommand Control(const PathError& error, double target_speed_mps);

  Config config_;
  double speed_mps_ = 0.0;  ///< speed commanded at the previous period
};

}  // namespace vtrb::controller
