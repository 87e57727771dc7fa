#pragma once

// Test and benchmark helper: taught paths of simple shapes and a closed loop of a tracker with a
// simulated unicycle (optionally with first-order actuator lag), commands held for a control
// period.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "controller/local_path.h"
#include "controller/tracker.h"
#include "robot/pose.h"

namespace vtrb::controller::testing {

/// Polyline drawn by a pen: straight lines and arcs, sampled every spacing_m.
class PathPen {
 public:
  explicit PathPen(double spacing_m = 0.2) : spacing_m_(spacing_m) { points_.push_back({0, 0}); }

  PathPen& Straight(double length_m) { return Arc(length_m, 0.0); }
  /// Arc of a signed radius (positive turns left) through angle_rad (> 0).
  PathPen& Turn(double radius_m, double angle_rad) {
    return Arc(std::abs(radius_m) * angle_rad, (radius_m > 0 ? 1.0 : -1.0) / std::abs(radius_m));
  }
  std::vector<Eigen::Vector2d> points() const { return points_; }

 private:
  PathPen& Arc(double length_m, double curvature) {
    const int steps = std::max(1, static_cast<int>(std::round(length_m / spacing_m_)));
    const double ds = length_m / steps;
    for (int i = 0; i < steps; ++i) {
      // Exact arc step.
      const double dh = curvature * ds;
      const double chord = std::abs(dh) > 1e-12 ? 2.0 * std::sin(0.5 * dh) / curvature : ds;
      const double mid = heading_ + 0.5 * dh;
      pos_ += chord * Eigen::Vector2d(std::cos(mid), std::sin(mid));
      heading_ += dh;
      points_.push_back(pos_);
    }
    return *this;
  }

  double spacing_m_;
  Eigen::Vector2d pos_{0, 0};
  double heading_ = 0.0;
  std::vector<Eigen::Vector2d> points_;
};

inline std::vector<Eigen::Vector2d> StraightPath() { return PathPen().Straight(20).points(); }
/// A full circle of radius 5 m, turning left.
inline std::vector<Eigen::Vector2d> CirclePath() { return PathPen().Turn(5, 2 * M_PI).points(); }
/// A closed 12 m x 12 m loop whose 90 deg corners are rounded at 3 m radius, then an S.
inline std::vector<Eigen::Vector2d> CurvyPath() {
  PathPen pen;
  pen.Straight(3);
  for (int i = 0; i < 4; ++i) pen.Turn(3, M_PI / 2).Straight(6);
  pen.Turn(-4, M_PI / 2).Turn(4, M_PI / 2).Straight(3);
  return pen.points();
}

/// The simulated vehicle.
struct PlantConfig {
  double lag_s = 0.0;          ///< first-order lag of v and omega on the command (0: none)
  double physics_dt_s = 0.01;  ///< integration step
  double pose_noise_m = 0.0;   ///< noise on the estimated position (per axis, Gaussian)
  double yaw_noise_rad = 0.0;  ///< and heading
  unsigned seed = 7;
};

/// One control period of the closed loop.
struct Sample {
  double t_s = 0.0;
  double lateral_m = 0.0;   ///< ground-truth lateral error to the taught path
  double progress_m = 0.0;  ///< ground-truth arc length of the closest point
  robot::TwistCommand command;
  double speed_mps = 0.0;  ///< actual speed
};

struct RunResult {
  std::vector<Sample> samples;
  Pose3 final_pose = Pose3::Identity();
  double final_remaining_m = 0.0;  ///< signed distance along the path's end tangent to its end
  bool stopped = false;            ///< came to rest at the end before the time limit
};

/// Drives the tracker from a start offset (lateral_m to the left, heading_rad counter-clockwise
/// relative to the path's start) until it rests at the end or max_time_s passes.
inline RunResult RunClosedLoop(PathTracker& tracker, const std::vector<Eigen::Vector2d>& points,
                               double lateral_m, double heading_rad, const PlantConfig& plant,
                               double max_time_s = 120.0) {
  const TaughtPath path(points, {});
  LocalPathBuilder builder(path, {});
  const PathPoint start = path.At(0.0);
  double x = start.x_m - std::sin(start.heading_rad) * lateral_m;
  double y = start.y_m + std::cos(start.heading_rad) * lateral_m;
  double yaw = start.heading_rad + heading_rad;
  double v = 0.0, omega = 0.0;
  std::mt19937 rng(plant.seed);
  std::normal_distribution<double> unit(0.0, 1.0);

  RunResult result;
  const double period = 1.0 / tracker.rate_hz();
  const int substeps = std::max(1, static_cast<int>(std::round(period / plant.physics_dt_s)));
  const double h = period / substeps;
  double progress = 0.0;
  int rest_periods = 0;
  for (double t = 0.0; t < max_time_s; t += period) {
    // Ground-truth error, then the estimate the tracker sees.
    const Eigen::Vector2d p(x, y);
    progress = path.Closest(p, progress - 1.0, progress + 2.0);
    const PathPoint at = path.At(progress);
    const double lateral =
        -std::sin(at.heading_rad) * (x - at.x_m) + std::cos(at.heading_rad) * (y - at.y_m);
    const Pose3 T_frame_vehicle =
        PlanarPose(x + plant.pose_noise_m * unit(rng), y + plant.pose_noise_m * unit(rng),
                   yaw + plant.yaw_noise_rad * unit(rng));
    const robot::TwistCommand command = tracker.Update(builder.Build(T_frame_vehicle));
    result.samples.push_back({.t_s = t,
                              .lateral_m = lateral,
                              .progress_m = progress,
                              .command = command,
                              .speed_mps = v});

    // The command held for one period; the actuators follow it with a first-order lag.
    for (int i = 0; i < substeps; ++i) {
      const double a = plant.lag_s > 0 ? 1.0 - std::exp(-h / plant.lag_s) : 1.0;
      v += a * (command.linear_mps - v);
      omega += a * (command.angular_radps - omega);
      const double mid = yaw + 0.5 * omega * h;
      x += v * h * std::cos(mid);
      y += v * h * std::sin(mid);
      yaw += omega * h;
    }

    // At rest near the end for a second: done.
    const bool resting = std::abs(v) < 1e-3 && std::abs(command.linear_mps) < 1e-9;
    rest_periods = (resting && path.length_m() - progress < 0.5) ? rest_periods + 1 : 0;
    if (rest_periods >= static_cast<int>(tracker.rate_hz())) {
      result.stopped = true;
      break;
    }
  }
  result.final_pose = PlanarPose(x, y, yaw);
  const PathPoint end = path.At(path.length_m());
  result.final_remaining_m =
      std::cos(end.heading_rad) * (end.x_m - x) + std::sin(end.heading_rad) * (end.y_m - y);
  return result;
}

/// RMSE of the lateral error over the samples whose progress is at least from_m.
inline double LateralRmse(const RunResult& run, double from_m) {
  double sum = 0.0;
  int count = 0;
  for (const Sample& s : run.samples) {
    if (s.progress_m < from_m) continue;
    sum += s.lateral_m * s.lateral_m;
    ++count;
  }
  return count ? std::sqrt(sum / count) : NAN;
}

}  // namespace vtrb::controller::testing
