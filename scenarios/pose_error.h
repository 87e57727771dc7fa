#pragma once

#include <cmath>
#include <numbers>

#include "robot/pose.h"

namespace vtrb::scenarios {

/// How far a localized pose is from the ground truth in the ground plane: the horizontal distance
/// (metres) and the heading difference (degrees, >= 0). Both poses in the same frame (the taught
/// vertex's, so that the map's own VO drift is left out).
struct PlanarError {
  double m = 0.0;
  double deg = 0.0;
};

inline PlanarError PlanarErrorOf(const Pose3& T_vertex_true, const Pose3& T_vertex_estimate) {
  const Pose3 error = T_vertex_true.inverse() * T_vertex_estimate;
  const double yaw = std::atan2(error.linear()(1, 0), error.linear()(0, 0));
  return {error.translation().head<2>().norm(), std::abs(yaw) * 180.0 / std::numbers::pi};
}

/// A localization is wrong when its pose is more than 0.5 m or 5 deg off the truth: the
/// comparison's wrong-pose rate and a run's wrong localizations count the same ones.
inline bool IsWrongPose(const PlanarError& error) { return error.m > 0.5 || error.deg > 5.0; }

}  // namespace vtrb::scenarios
