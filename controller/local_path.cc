#include "controller/local_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "robot/util/angle.h"
#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

/// Unit tangent and left normal of a heading.
Eigen::Vector2d Tangent(double heading) { return {std::cos(heading), std::sin(heading)}; }
Eigen::Vector2d Normal(double heading) { return {-std::sin(heading), std::cos(heading)}; }

void Require(bool ok, const char* who, const char* field, const char* allowed) {
  if (!ok) throw InputError(std::string(who) + ": field '" + field + "' must be " + allowed);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// LocalPathGeometry

LocalPathGeometry::LocalPathGeometry(const LocalPath& path) : path_(path) {
  VTRB_CHECK(!path.points.empty());
  s_.resize(path.points.size());
  s_[0] = 0.0;
  for (size_t i = 1; i < path.points.size(); ++i) {
    const PathPoint& a = path.points[i - 1];
    const PathPoint& b = path.points[i];
    s_[i] = s_[i - 1] + std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  }
}

bool LocalPathGeometry::ends_here() const { return path_.distance_to_end_m <= length_m() + 1e-6; }

PathProjection LocalPathGeometry::Project(const Eigen::Vector2d& p, int first_segment,
                                          double max_s_m) const {
  const std::vector<PathPoint>& pts = path_.points;
  const int n = static_cast<int>(pts.size());
  PathProjection best;

  // One point: the line through it along its heading.
  if (n == 1) {
    const Eigen::Vector2d origin(pts[0].x_m, pts[0].y_m);
    const double along = Tangent(pts[0].heading_rad).dot(p - origin);
    best.s_m = along;
    best.foot = origin + along * Tangent(pts[0].heading_rad);
    best.lateral_m = Normal(pts[0].heading_rad).dot(p - best.foot);
    best.heading_rad = pts[0].heading_rad;
    best.curvature_per_m = pts[0].curvature_per_m;
    return best;
  }

  // Closest point over the segments in the window; the end segments extend as rays.
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_t = 0.0;
  const int first = std::clamp(first_segment, 0, n - 2);
  for (int i = first; i <= n - 2; ++i) {
    if (i > first && s_[i] > max_s_m) break;
    const Eigen::Vector2d a(pts[i].x_m, pts[i].y_m);
    const Eigen::Vector2d b(pts[i + 1].x_m, pts[i + 1].y_m);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0 ? ab.dot(p - a) / len2 : 0.0;
    const double t_min = (i == 0) ? -std::numeric_limits<double>::infinity() : 0.0;
    const double t_max = (i == n - 2) ? std::numeric_limits<double>::infinity() : 1.0;
    t = std::clamp(t, t_min, t_max);
    const Eigen::Vector2d foot = a + t * ab;
    const double d2 = (p - foot).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_t = t;
      best.segment = i;
      best.foot = foot;
    }
  }

  // Arc length, heading and curvature at the foot, interpolated along the segment.
  const int i = best.segment;
  const PathPoint& a = pts[i];
  const PathPoint& b = pts[i + 1];
  const double w = std::clamp(best_t, 0.0, 1.0);
  best.s_m = s_[i] + best_t * (s_[i + 1] - s_[i]);
  best.heading_rad = a.heading_rad + w * WrapAngle(b.heading_rad - a.heading_rad);
  best.curvature_per_m = a.curvature_per_m + w * (b.curvature_per_m - a.curvature_per_m);
  best.lateral_m = Normal(best.heading_rad).dot(p - best.foot);
  // Beyond the last point the path is the ray along the segment: use its direction for the side.
  if (best_t > 1.0 || best_t < 0.0) {
    const Eigen::Vector2d ab(b.x_m - a.x_m, b.y_m - a.y_m);
    best.lateral_m = Normal(std::atan2(ab.y(), ab.x())).dot(p - best.foot);
  }
  return best;
}

VehicleOnPath LocateVehicle(const LocalPathGeometry& geometry) {
  // The vehicle is the origin; the local path starts near it, so a short window suffices.
  const PathProjection at = geometry.Project(Eigen::Vector2d::Zero(), 0, 3.0);
  VehicleOnPath out;
  out.error.lateral_m = at.lateral_m;
  out.error.heading_rad = WrapAngle(-at.heading_rad);
  out.error.curvature_per_m = at.curvature_per_m;
  out.s_m = at.s_m;
  out.remaining_m = geometry.path().distance_to_end_m - at.s_m;
  return out;
}

// ---------------------------------------------------------------------------------------------
// TaughtPath

TaughtPath::TaughtPath(std::vector<Eigen::Vector2d> points_frame, const Config& config)
    : points_(std::move(points_frame)) {
  Require(config.curvature_window_m > 0 && config.curvature_window_m <= 10, "taught path",
          "curvature_window_m", "in (0, 10] m");
  Require(points_.size() >= 2, "taught path", "points", "at least 2 positions");
  const size_t n = points_.size();

  // Cumulative arc length.
  s_.assign(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    const double step = (points_[i] - points_[i - 1]).norm();
    Require(step >= 1e-3, "taught path", "points", "at least 1 mm apart");
    s_[i] = s_[i - 1] + step;
  }

  // Heading at each vertex: direction of the central difference, unwrapped to be continuous.
  heading_rad_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = points_[std::min(i + 1, n - 1)] - points_[i == 0 ? 0 : i - 1];
    heading_rad_[i] = std::atan2(d.y(), d.x());
    if (i > 0)
      heading_rad_[i] = heading_rad_[i - 1] + WrapAngle(heading_rad_[i] - heading_rad_[i - 1]);
  }

  // Curvature: change of the segments' heading over a window of arc length centred on the vertex.
  std::vector<double> segment_heading(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d d = points_[i + 1] - points_[i];
    segment_heading[i] = std::atan2(d.y(), d.x());
    if (i > 0) {
      segment_heading[i] =
          segment_heading[i - 1] + WrapAngle(segment_heading[i] - segment_heading[i - 1]);
    }
  }
  const double half = 0.5 * config.curvature_window_m;
  curvature_per_m_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    // Segments whose midpoints are the farthest within the window behind and ahead.
    size_t lo = i == 0 ? 0 : i - 1;
    while (lo > 0 && s_[i] - 0.5 * (s_[lo - 1] + s_[lo]) <= half) --lo;
    size_t hi = std::min(i, n - 2);
    while (hi + 1 < n - 1 && 0.5 * (s_[hi + 1] + s_[hi + 2]) - s_[i] <= half) ++hi;
    const double ds = 0.5 * (s_[hi] + s_[hi + 1]) - 0.5 * (s_[lo] + s_[lo + 1]);
    curvature_per_m_[i] = ds > 1e-9 ? (segment_heading[hi] - segment_heading[lo]) / ds : 0.0;
  }
}

PathPoint TaughtPath::At(double s_m) const {
  const double s = std::clamp(s_m, 0.0, length_m());
  const size_t i = std::min<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin() - 1,
                                    points_.size() - 2);
  const double w = (s - s_[i]) / (s_[i + 1] - s_[i]);
  const Eigen::Vector2d p = (1.0 - w) * points_[i] + w * points_[i + 1];
  return {.x_m = p.x(),
          .y_m = p.y(),
          .heading_rad = (1.0 - w) * heading_rad_[i] + w * heading_rad_[i + 1],
          .curvature_per_m = (1.0 - w) * curvature_per_m_[i] + w * curvature_per_m_[i + 1]};
}

double TaughtPath::Closest(const Eigen::Vector2d& p, double s_min, double s_max) const {
  double best_s = std::clamp(s_min, 0.0, length_m());
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    if (s_[i + 1] < s_min) continue;
    if (s_[i] > s_max) break;
    // The part of the segment inside the window.
    const Eigen::Vector2d ab = points_[i + 1] - points_[i];
    const double length = s_[i + 1] - s_[i];
    const double t_min = std::clamp((s_min - s_[i]) / length, 0.0, 1.0);
    const double t_max = std::clamp((s_max - s_[i]) / length, 0.0, 1.0);
    const double t = std::clamp(ab.dot(p - points_[i]) / ab.squaredNorm(), t_min, t_max);
    const double d2 = (p - points_[i] - t * ab).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s_[i] + t * (s_[i + 1] - s_[i]);
    }
  }
  return best_s;
}

double TaughtPath::LateralError(const Eigen::Vector2d& p, double s_min, double s_max) const {
  const PathPoint at = At(Closest(p, s_min, s_max));
  return Normal(at.heading_rad).dot(p - Eigen::Vector2d(at.x_m, at.y_m));
}

// ---------------------------------------------------------------------------------------------
// LocalPathBuilder

LocalPathBuilder::LocalPathBuilder(const TaughtPath& path, const Config& config)
    : path_(path), config_(config) {
  const char* who = "local path builder";
  Require(config.spacing_m >= 0.01 && config.spacing_m <= 1.0, who, "spacing_m", "in [0.01, 1] m");
  Require(config.length_m >= 1.0 && config.length_m <= 100.0, who, "length_m", "in [1, 100] m");
  Require(config.search_back_m >= 0 && config.search_back_m <= 100, who, "search_back_m",
          "in [0, 100] m");
  Require(config.search_ahead_m > 0 && config.search_ahead_m <= 100, who, "search_ahead_m",
          "in (0, 100] m");
}

LocalPath LocalPathBuilder::Build(const Pose3& T_frame_vehicle) {
  // Closest point of the taught path within the window around the last progress.
  const Eigen::Vector2d p_vehicle = T_frame_vehicle.translation().head<2>();
  const double yaw = YawOf(T_frame_vehicle);
  progress_m_ = path_.Closest(p_vehicle, progress_m_ - config_.search_back_m,
                              progress_m_ + config_.search_ahead_m);

  // Samples from the closest point ahead, expressed in the vehicle frame (planar).
  const Eigen::Rotation2Dd R_vehicle_frame(-yaw);
  LocalPath local;
  local.distance_to_end_m = path_.length_m() - progress_m_;
  const double length = std::min(config_.length_m, local.distance_to_end_m);
  const int count = static_cast<int>(std::floor(length / config_.spacing_m + 1e-9)) + 1;
  local.points.reserve(count + 1);
  for (int k = 0; k <= count; ++k) {
    const double s = progress_m_ + std::min(k * config_.spacing_m, length);
    if (k == count && s - (progress_m_ + (k - 1) * config_.spacing_m) < 1e-6) break;
    const PathPoint at = path_.At(s);
    const Eigen::Vector2d p = R_vehicle_frame * (Eigen::Vector2d(at.x_m, at.y_m) - p_vehicle);
    local.points.push_back({.x_m = p.x(),
                            .y_m = p.y(),
                            .heading_rad = WrapAngle(at.heading_rad - yaw),
                            .curvature_per_m = at.curvature_per_m});
  }
  return local;
}

}  // namespace vtrb::controller
