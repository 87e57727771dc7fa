#pragma once

#include <cmath>
#include <numbers>
#include <vector>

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

/// How far the taught map's poses, composed from the teach's VO, have drifted from the ground
/// truth over a stretch of the path. Each window runs from a vertex to the first vertex at least
/// `window_m` of true travel later; its error is the planar error of the map's relative pose
/// between the two against the truth's, as a share of the travel. Localization and path tracking
/// work relative to nearby vertices, so this is the error a repeat inherits where it drives that
/// far without a localization.
struct MapDrift {
  double window_m = 0.0;
  int windows = 0;              ///< 0: the path is shorter than a window (the rest is 0)
  double max_percent = 0.0;     ///< the worst window: error / travel x 100
  double max_m = 0.0;           ///< its error
  double at_m = 0.0;            ///< where it starts, metres of true travel from the first vertex
  double median_percent = 0.0;  ///< over all windows (the upper middle of an even count)
};

/// The drift of `T_map_vertex` (the map's vertex poses, any common frame) against
/// `T_world_vertex` (their ground truth, same length) over windows of `window_m` (> 0).
MapDrift MapDriftOf(const std::vector<Pose3>& T_map_vertex,
                    const std::vector<Pose3>& T_world_vertex, double window_m);

}  // namespace vtrb::scenarios
