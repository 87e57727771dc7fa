#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "robot/pose.h"

namespace vtrb::controller {

/// One sample of a path: position and heading in some planar frame, and the path's curvature.
struct PathPoint {
  double x_m = 0.0;              ///< metres
  double y_m = 0.0;              ///< metres
  double heading_rad = 0.0;      ///< direction of travel, radians, counter-clockwise from +x
  double curvature_per_m = 0.0;  ///< 1/m, positive turning left
};

/// The taught path ahead of the vehicle, what every tracker takes as input. Points are in the
/// current *estimated* vehicle frame (metres, x forward, y left), ordered along the path, roughly
/// evenly spaced (0.1-0.25 m), points[0] at (or just behind) the point of the path closest to the
/// vehicle, covering several metres ahead (more than the horizon plus the braking distance).
struct LocalPath {
  std::vector<PathPoint> points;
  /// Arc length from points[0] to the end of the taught path, metres; infinity for an endless path.
  /// When it is no more than the arc length of the points, the last point is the path's end.
  double distance_to_end_m = std::numeric_limits<double>::infinity();
};

/// Where a point lies relative to a LocalPath.
struct PathProjection {
  double s_m = 0.0;                ///< arc length from points[0] (below 0 or past the last point
                                   ///< when the point lies beyond an end: the end segments extend)
  double lateral_m = 0.0;          ///< signed distance of the point from the path, + to its left
  double heading_rad = 0.0;        ///< path heading at the projection
  double curvature_per_m = 0.0;    ///< path curvature at the projection
  Eigen::Vector2d foot{0.0, 0.0};  ///< the projection itself, same frame as the path
  int segment = 0;                 ///< index i of the segment [points[i], points[i+1]]
};

/// Arc-length geometry of a LocalPath: cumulative distances and projection of points onto it.
/// Keeps a reference to the path: the path must outlive it.
class LocalPathGeometry {
 public:
  /// Requires at least one point (VTRB_CHECK).
  explicit LocalPathGeometry(const LocalPath& path);

  /// Projects p (path frame) onto the segments first_segment.. whose start lies within
  /// max_s_m of arc length; the first and last segments extend as rays. With one point, the path
  /// is the line through it along its heading.
  PathProjection Project(const Eigen::Vector2d& p, int first_segment = 0,
                         double max_s_m = std::numeric_limits<double>::infinity()) const;

  /// Arc length of points[i] from points[0], metres.
  double s(int i) const { return s_[i]; }
  /// Arc length of the last point, metres.
  double length_m() const { return s_.back(); }
  /// True when the path's end is the last point (distance_to_end_m within the points).
  bool ends_here() const;
  const LocalPath& path() const { return path_; }

 private:
  const LocalPath& path_;
  std::vector<double> s_;
};

/// The tracker's errors at the vehicle (the origin of the LocalPath's frame).
struct PathError {
  double lateral_m = 0.0;    ///< signed distance from the path, metres, positive to the path's left
  double heading_rad = 0.0;  ///< vehicle heading minus path heading, radians, counter-clockwise
  double curvature_per_m =
      0.0;  ///< path curvature at the closest point, 1/m, positive turning left
};

/// Errors of the vehicle (at the origin) relative to the path, and the remaining distance to its
/// end (metres, negative once the vehicle has passed the end).
struct VehicleOnPath {
  PathError error;
  double remaining_m = std::numeric_limits<double>::infinity();
  double s_m = 0.0;  ///< arc length of the vehicle's projection from points[0]
};
VehicleOnPath LocateVehicle(const LocalPathGeometry& geometry);

/// A taught path as a polyline of positions in some planar frame ("frame": the map or odometry
/// frame of the pose estimate), with headings from the polyline and curvature from the change of
/// heading, smoothed over a window. Fixed once built.
class TaughtPath {
 public:
  struct Config {
    double curvature_window_m = 0.6;  ///< curvature = change of heading over this arc length

    bool operator==(const Config&) const = default;
  };

  /// Needs at least two points, no two consecutive ones closer than 1 mm; throws vtrb::InputError
  /// otherwise (field "points") or when the config is out of range.
  TaughtPath(std::vector<Eigen::Vector2d> points_frame, const Config& config);

  /// The path's sample at arc length s (clamped to [0, length]), in the path's frame.
  PathPoint At(double s_m) const;
  /// Arc length of the point closest to p among the path's points with arc length in
  /// [s_min, s_max].
  double Closest(const Eigen::Vector2d& p_frame, double s_min, double s_max) const;
  /// Signed lateral distance of p from the path at the closest arc length in [s_min, s_max].
  double LateralError(const Eigen::Vector2d& p_frame, double s_min, double s_max) const;

  double length_m() const { return s_.back(); }
  const std::vector<Eigen::Vector2d>& points() const { return points_; }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> s_;            ///< cumulative arc length at each vertex
  std::vector<double> heading_rad_;  ///< at each vertex (unwrapped, continuous)
  std::vector<double> curvature_per_m_;
};

/// Builds the LocalPath for a tracker from a TaughtPath and the estimated pose T_frame_vehicle,
/// following the vehicle's progress so that a path that crosses or nears itself is not confused.
/// Planar: uses the pose's x, y and yaw only. Keeps a reference to the path: the path must outlive
/// the builder.
class LocalPathBuilder {
 public:
  struct Config {
    double spacing_m = 0.1;       ///< between LocalPath points
    double length_m = 5.0;        ///< of path ahead of the vehicle
    double search_back_m = 1.0;   ///< window for the closest point behind the last progress
    double search_ahead_m = 3.0;  ///< and ahead of it

    bool operator==(const Config&) const = default;
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  LocalPathBuilder(const TaughtPath& path, const Config& config);

  /// The local path for the estimated pose. The first call searches the first search_ahead_m of
  /// the path (a loop's end is not mistaken for its start); later calls search a window around
  /// the previous progress.
  LocalPath Build(const Pose3& T_frame_vehicle);

  /// Arc length along the taught path of the vehicle's closest point at the last Build, metres.
  double progress_m() const { return progress_m_; }
  /// Restarts the search at this arc length (the first Build otherwise searches from the start).
  void SetProgress(double progress_m) { progress_m_ = progress_m; }

 private:
  const TaughtPath& path_;
  Config config_;
  double progress_m_ = 0.0;
};

}  // namespace vtrb::controller
