#pragma once

#include <string>
#include <vector>

#include "scenes/world.h"

namespace vtrb::scenes {

/// What the Grizzly can drive: its size, the slopes it climbs and the curves it follows at the
/// teach speed.
struct DrivabilityLimits {
  double half_width_m = 0.67;   ///< half the width over the tyres (track 1.074 m + tyre 0.267 m)
  double margin_m = 0.3;        ///< clearance kept beyond the half-width
  double max_grade_deg = 15.0;  ///< slope along the route
  double max_cross_slope_deg = 10.0;  ///< slope across the route
  double max_curvature_per_m = 1.0 / 2.5;
  double sample_spacing_m = 0.25;  ///< the route is checked at this spacing
};

/// The result of checking a generated world's route against the limits.
struct DrivabilityReport {
  double length_m = 0.0;
  double min_clearance_m = 0.0;  ///< from the route's centre line to the nearest obstacle
  std::string nearest_obstacle;
  double nearest_at_m = 0.0;  ///< distance along the route where the clearance is smallest
  double max_grade_deg = 0.0;
  double max_cross_slope_deg = 0.0;
  double max_curvature_per_m = 0.0;
  std::vector<std::string> problems;  ///< one line per limit broken; empty when drivable

  bool drivable() const { return problems.empty(); }
};

/// Checks the route of `world`: clearance to every obstacle footprint, slopes along and across it
/// on the terrain, and curvature.
DrivabilityReport CheckDrivability(const GeneratedWorld& world, const DrivabilityLimits& limits);

}  // namespace vtrb::scenes
