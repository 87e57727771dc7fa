#pragma once

#include <vector>

#include "controller/local_path.h"

namespace vtrb::controller {

/// Speed by curvature of the path ahead, as in VT&R3's path tracker (0.6 / 0.8 / 1.0 / 1.5 m/s),
/// capped at max_speed_mps (0.8 m/s, the paper's limit), with a planned deceleration before tight
/// curves and to a stop at the path's end.
struct SpeedScheduleConfig {
  double max_speed_mps = 0.8;  ///< cap over the whole schedule
  /// Ascending curvature bounds, 1/m: |curvature| <= bound[i] allows speeds_mps[i].
  std::vector<double> curvature_bounds_per_m{0.05, 0.1, 0.25};
  /// One more entry than curvature_bounds_per_m: the last applies above the last bound.
  std::vector<double> speeds_mps{1.5, 1.0, 0.8, 0.6};
  double preview_m = 0.5;           ///< a point's curvature = max |curvature| within this ahead
  double planned_decel_mps2 = 0.4;  ///< deceleration planned for curves and the stop
  double stop_tolerance_m = 0.01;   ///< at the end when the remaining distance is below this

  bool operator==(const SpeedScheduleConfig&) const = default;

  /// Throws vtrb::InputError naming the field when a value is out of range.
  void Validate(const char* who) const;
};

/// Speed limit along one LocalPath: schedule by curvature, then backwards so that no point asks
/// for more deceleration than planned, down to zero at the path's end (when it is in the path).
/// Built for one control period; keeps a reference to the config, which must outlive it.
class SpeedProfile {
 public:
  SpeedProfile(const LocalPathGeometry& geometry, const SpeedScheduleConfig& config);

  /// Speed limit at arc length s from points[0] (interpolated; the end's stop curve applies for s
  /// beyond the points; zero at or past the end).
  double At(double s_m) const;

  /// The scheduled speed for a curvature, before the deceleration planning.
  static double Scheduled(double curvature_per_m, const SpeedScheduleConfig& config);

 private:
  const SpeedScheduleConfig& config_;
  std::vector<double> s_;
  std::vector<double> v_;
  double end_s_m_;  ///< arc length of the path's end from points[0] (may be infinite)
};

}  // namespace vtrb::controller
