#pragma once

#include <Eigen/Core>
#include <vector>

#include "robot/util/name_value.h"

namespace vtrb::scenes {

/// The part of a world's route that a scenario, comparison or dataset drives (the `route:`
/// block of their files).
struct RoutePartConfig {
  double from_m = 0.0;    ///< its start, metres along the world's route
  double length_m = 0.0;  ///< its length, metres; 0: to the route's end

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(from_m));
    a->Visit(VTRB_NVP(length_m));
  }
  /// Throws vtrb::FieldError: from_m >= 0, length_m 0 or >= 3 m.
  void Validate() const {
    CheckField(from_m >= 0, "from_m", ">= 0 m");
    CheckField(length_m == 0 || length_m >= 3, "length_m", "0 (all) or >= 3 m");
  }
  bool operator==(const RoutePartConfig&) const = default;
};

/// A route to teach: a densely sampled path on the ground, world frame (x east, y north), metres.
/// Distances along it are arc length from the first point.
class Route {
 public:
  /// Throws vtrb::InputError if there are fewer than two points or two consecutive points coincide.
  explicit Route(std::vector<Eigen::Vector2d> points);

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  /// Arc length at each point, metres (the first is 0).
  const std::vector<double>& cumulative() const { return cumulative_; }
  double Length() const { return cumulative_.back(); }
  /// Point at `distance_m` along the route (clamped to [0, Length()]).
  Eigen::Vector2d PointAt(double distance_m) const;
  /// Heading of the route's tangent at `distance_m`, radians from +x, counter-clockwise.
  double HeadingAt(double distance_m) const;
  /// Signed curvature at `distance_m`, 1/m, positive turning left: the change of heading across
  /// the points either side, over the distance between them.
  double CurvatureAt(double distance_m) const;
  /// Largest |curvature| over the route, 1/m.
  double MaxCurvature() const;
  /// The route between arc lengths `from_m` and `to_m` (clamped to the route): its points there,
  /// with the two ends interpolated.
  std::vector<Eigen::Vector2d> Section(double from_m, double to_m) const;

 private:
  std::size_t SegmentAt(double distance_m) const;

  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;
};

/// Distance from `p` to the polyline through `points` (metres, same frame).
double DistanceToPolyline(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p);

/// Turns the control points of a route into a drivable path: each interior corner is replaced by a
/// circular arc of `corner_radius_m` (smaller where the neighbouring legs are too short for it),
/// and the result is sampled every `spacing_m` or closer. A `closed` route returns to its first
/// point and rounds that corner too; it starts in the middle of its first leg's straight part.
/// With `corner_radius_m` = 0 the corners stay sharp. Throws vtrb::InputError on fewer than two
/// points, coincident consecutive points, or a reversal (a 180-degree corner).
std::vector<Eigen::Vector2d> SmoothRoute(const std::vector<Eigen::Vector2d>& control_points,
                                         bool closed, double corner_radius_m, double spacing_m);

}  // namespace vtrb::scenes
