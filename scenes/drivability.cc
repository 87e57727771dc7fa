#include "scenes/drivability.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace vtrb::scenes {

DrivabilityReport CheckDrivability(const GeneratedWorld& world, const DrivabilityLimits& limits) {
  DrivabilityReport report;
  const Route& route = world.route;
  report.length_m = route.Length();
  report.min_clearance_m = 1e9;
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;

  // Walk the route: clearance to each obstacle, and the terrain's slope along and across it.
  const int samples = static_cast<int>(std::ceil(route.Length() / limits.sample_spacing_m)) + 1;
  for (int i = 0; i < samples; ++i) {
    const double s = std::min(route.Length(), i * limits.sample_spacing_m);
    const Eigen::Vector2d p = route.PointAt(s);
    for (const Footprint& obstacle : world.obstacles) {
      const double d = obstacle.DistanceTo(p);
      if (d < report.min_clearance_m) {
        report.min_clearance_m = d;
        report.nearest_obstacle = obstacle.name;
        report.nearest_at_m = s;
      }
    }
    if (world.terrain) {
      const double heading = route.HeadingAt(s);
      const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
      const Eigen::Vector2d across(-along.y(), along.x());
      const Eigen::Vector2d gradient = world.terrain->GradientAt(p.x(), p.y());
      report.max_grade_deg =
          std::max(report.max_grade_deg, std::atan(std::abs(gradient.dot(along))) * kRadToDeg);
      report.max_cross_slope_deg = std::max(report.max_cross_slope_deg,
                                            std::atan(std::abs(gradient.dot(across))) * kRadToDeg);
    }
  }
  report.max_curvature_per_m = route.MaxCurvature();

  // Compare with the limits.
  auto problem = [&](const auto&... parts) {
    std::ostringstream line;
    (line << ... << parts);
    report.problems.push_back(line.str());
  };
  const double needed = limits.half_width_m + limits.margin_m;
  if (report.min_clearance_m < needed) {
    problem("clearance ", report.min_clearance_m, " m to '", report.nearest_obstacle, "' at ",
            report.nearest_at_m, " m along the route; needs ", needed, " m");
  }
  if (report.max_grade_deg > limits.max_grade_deg) {
    problem("grade ", report.max_grade_deg, " deg exceeds ", limits.max_grade_deg, " deg");
  }
  if (report.max_cross_slope_deg > limits.max_cross_slope_deg) {
    problem("cross slope ", report.max_cross_slope_deg, " deg exceeds ", limits.max_cross_slope_deg,
            " deg");
  }
  if (report.max_curvature_per_m > limits.max_curvature_per_m) {
    problem("curvature ", report.max_curvature_per_m, " 1/m exceeds ", limits.max_curvature_per_m,
            " 1/m (radius ", 1.0 / report.max_curvature_per_m, " m)");
  }
  return report;
}

}  // namespace vtrb::scenes
