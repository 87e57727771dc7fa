#include "scenes/route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "robot/util/angle.h"
#include "robot/util/input_error.h"

namespace vtrb::scenes {
namespace {

/// Appends points from `from` (excluded) to `to` (included) on a straight line, at most
/// `spacing_m` apart. Takes its ends by value: `from` is often an element of `out`.
void AppendLine(Eigen::Vector2d from, Eigen::Vector2d to, double spacing_m,
                std::vector<Eigen::Vector2d>& out) {
  const double length = (to - from).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing_m)));
  for (int k = 1; k <= steps; ++k) out.push_back(from + (to - from) * (double(k) / steps));
}

}  // namespace

Route::Route(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw InputError("route: needs at least two points");
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double step = (points_[i] - points_[i - 1]).norm();
    if (step < 1e-6) {
      throw InputError("route: points " + std::to_string(i - 1) + " and " + std::to_string(i) +
                       " coincide");
    }
    cumulative_.push_back(cumulative_.back() + step);
  }
}

std::size_t Route::SegmentAt(double distance_m) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), distance_m);
  const auto index = static_cast<std::size_t>(std::distance(cumulative_.begin(), it));
  return std::clamp<std::size_t>(index, 1, points_.size() - 1) - 1;
}

Eigen::Vector2d Route::PointAt(double distance_m) const {
  const double s = std::clamp(distance_m, 0.0, Length());
  const std::size_t i = SegmentAt(s);
  const double t = (s - cumulative_[i]) / (cumulative_[i + 1] - cumulative_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

double Route::HeadingAt(double distance_m) const {
  const std::size_t i = SegmentAt(std::clamp(distance_m, 0.0, Length()));
  const Eigen::Vector2d d = points_[i + 1] - points_[i];
  return std::atan2(d.y(), d.x());
}

double Route::CurvatureAt(double distance_m) const {
  // Heading change between the segments before and after the nearest interior point.
  if (points_.size() < 3) return 0.0;
  const double s = std::clamp(distance_m, 0.0, Length());
  const auto it = std::lower_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t i = static_cast<std::size_t>(std::distance(cumulative_.begin(), it));
  if (i > 0 && s - cumulative_[i - 1] < cumulative_[i] - s) --i;
  i = std::clamp<std::size_t>(i, 1, points_.size() - 2);
  const Eigen::Vector2d a = points_[i] - points_[i - 1];
  const Eigen::Vector2d b = points_[i + 1] - points_[i];
  const double turn = WrapAngle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()));
  return turn / (0.5 * (a.norm() + b.norm()));
}

double Route::MaxCurvature() const {
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < points_.size(); ++i) {
    worst = std::max(worst, std::abs(CurvatureAt(cumulative_[i])));
  }
  return worst;
}

double DistanceToPolyline(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d d = points[i + 1] - points[i];
    const double t = std::clamp((p - points[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (points[i] + t * d - p).norm());
  }
  return best;
}

std::vector<Eigen::Vector2d> Route::Section(double from_m, double to_m) const {
  const double s0 = std::clamp(from_m, 0.0, Length());
  const double s1 = std::clamp(to_m, s0, Length());
  std::vector<Eigen::Vector2d> section = {PointAt(s0)};
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (cumulative_[i] > s0 + 1e-6 && cumulative_[i] < s1 - 1e-6) section.push_back(points_[i]);
  }
  section.push_back(PointAt(s1));
  return section;
}

std::vector<Eigen::Vector2d> SmoothRoute(const std::vector<Eigen::Vector2d>& control_points,
                                         bool closed, double corner_radius_m, double spacing_m) {
  // Validate the control points and drop a repeated closing point.
  std::vector<Eigen::Vector2d> p = control_points;
  if (closed && p.size() > 2 && (p.front() - p.back()).norm() < 1e-6) p.pop_back();
  if (p.size() < 2 || (closed && p.size() < 3)) {
    throw InputError("route: needs at least two points (three when closed)");
  }
  const std::size_t n = p.size();
  const std::size_t legs = closed ? n : n - 1;
  for (std::size_t i = 0; i < legs; ++i) {
    if ((p[(i + 1) % n] - p[i]).norm() < 1e-6) {
      throw InputError("route: points " + std::to_string(i) + " and " +
                       std::to_string((i + 1) % n) + " coincide");
    }
  }

  // For each corner: where its arc starts and ends on the two legs, and the arc itself. A leg
  // gives at most half its length to each of its two corners.
  struct Corner {
    Eigen::Vector2d entry, exit, centre;
    double radius = 0.0;
    double turn = 0.0;  // signed heading change, radians
  };
  std::vector<Corner> corners(n);
  auto leg_length = [&](std::size_t from) { return (p[(from + 1) % n] - p[from]).norm(); };
  for (std::size_t i = 0; i < n; ++i) {
    Corner& c = corners[i];
    c.entry = c.exit = c.centre = p[i];
    const bool interior = closed || (i > 0 && i + 1 < n);
    if (!interior || corner_radius_m <= 0.0) continue;
    const std::size_t prev = (i + n - 1) % n;
    const Eigen::Vector2d in = (p[i] - p[prev]).normalized();
    const Eigen::Vector2d out = (p[(i + 1) % n] - p[i]).normalized();
    c.turn = WrapAngle(std::atan2(out.y(), out.x()) - std::atan2(in.y(), in.x()));
    if (std::abs(c.turn) > std::numbers::pi - 1e-3) {
      throw InputError("route: the path reverses at point " + std::to_string(i));
    }
    if (std::abs(c.turn) < 1e-6) continue;
    const double half_tan = std::tan(0.5 * std::abs(c.turn));
    const double room = 0.5 * std::min(leg_length(prev), leg_length(i));
    c.radius = std::min(corner_radius_m, room / half_tan);
    const double cut = c.radius * half_tan;
    c.entry = p[i] - in * cut;
    c.exit = p[i] + out * cut;
    const Eigen::Vector2d left_of_in(-in.y(), in.x());
    c.centre = c.entry + left_of_in * (c.turn > 0 ? c.radius : -c.radius);
  }

  // Walk the legs: straight from the previous corner's exit to the next corner's entry, then
  // around that corner's arc. A closed route starts halfway along its first leg.
  std::vector<Eigen::Vector2d> out;
  auto append_arc = [&](const Corner& c) {
    if (c.radius <= 0.0) return;
    const double a0 = std::atan2(c.entry.y() - c.centre.y(), c.entry.x() - c.centre.x());
    const int steps =
        std::max(2, static_cast<int>(std::ceil(std::abs(c.turn) * c.radius / spacing_m)));
    for (int k = 1; k <= steps; ++k) {
      const double a = a0 + c.turn * k / steps;
      out.push_back(c.centre + c.radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  };
  if (closed) {
    const Eigen::Vector2d start = 0.5 * (corners[0].exit + corners[1].entry);
    out.push_back(start);
    for (std::size_t k = 1; k <= n; ++k) {
      const Corner& c = corners[k % n];
      AppendLine(out.back(), c.entry, spacing_m, out);
      append_arc(c);
    }
    AppendLine(out.back(), start, spacing_m, out);
  } else {
    out.push_back(p[0]);
    for (std::size_t i = 1; i < n; ++i) {
      AppendLine(out.back(), corners[i].entry, spacing_m, out);
      append_arc(corners[i]);
    }
  }

  // Drop points that nearly coincide (arcs of zero length, legs fully used by corners).
  std::vector<Eigen::Vector2d> clean = {out.front()};
  for (std::size_t i = 1; i < out.size(); ++i) {
    if ((out[i] - clean.back()).norm() > 1e-6) clean.push_back(out[i]);
  }
  return clean;
}

}  // namespace vtrb::scenes
