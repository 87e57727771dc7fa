#include "scenarios/world_job.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "robot/util/atomic_file.h"
#include "scenarios/image_io.h"
#include "scenes/drivability.h"
#include "scenes/world.h"

namespace vtrb::scenarios {
namespace {

/// Top-down map of a generated world at `px_per_m`: ground shaded by height, obstacles in dark
/// red, the route in blue with its start marked.
robot::RgbImage DrawMap(const scenes::GeneratedWorld& world, double px_per_m) {
  // The drawn area: the route's bounding box plus the obstacles near it, with a border.
  Eigen::AlignedBox2d box;
  for (const auto& p : world.route.points()) box.extend(p);
  const Eigen::AlignedBox2d route_box = box;
  for (const auto& o : world.obstacles) {
    if (route_box.exteriorDistance(o.centre) < 30.0) box.extend(o.centre);
  }
  box.min() -= Eigen::Vector2d(8, 8);
  box.max() += Eigen::Vector2d(8, 8);
  const int width = static_cast<int>(std::ceil(box.sizes().x() * px_per_m));
  const int height = static_cast<int>(std::ceil(box.sizes().y() * px_per_m));
  auto to_px = [&](const Eigen::Vector2d& p) {
    return cv::Point2d((p.x() - box.min().x()) * px_per_m, (box.max().y() - p.y()) * px_per_m);
  };

  // Ground: green, lighter where higher.
  cv::Mat image(height, width, CV_8UC3);
  const double lo = world.terrain ? world.terrain->min_height() : 0.0;
  const double range = world.terrain ? std::max(world.terrain->max_height() - lo, 1e-3) : 1.0;
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const double x = box.min().x() + (c + 0.5) / px_per_m;
      const double y = box.max().y() - (r + 0.5) / px_per_m;
      const double t = world.terrain ? (world.GroundHeight(x, y) - lo) / range : 0.5;
      image.at<cv::Vec3b>(r, c) =
          cv::Vec3b(static_cast<uchar>(120 + 80 * t), static_cast<uchar>(160 + 70 * t),
                    static_cast<uchar>(110 + 70 * t));
    }
  }

  // Obstacles, then the route and its start.
  const cv::Scalar obstacle(150, 30, 30);
  for (const auto& o : world.obstacles) {
    if (o.radius_m > 0) {
      cv::circle(image, to_px(o.centre), std::max(1, int(std::lround(o.radius_m * px_per_m))),
                 obstacle, cv::FILLED, cv::LINE_AA);
      continue;
    }
    const cv::RotatedRect rect(to_px(o.centre),
                               cv::Size2f(float(2 * o.half_size_m.x() * px_per_m),
                                          float(2 * o.half_size_m.y() * px_per_m)),
                               float(-o.yaw_rad * 180.0 / M_PI));
    cv::Point2f corners[4];
    rect.points(corners);
    std::vector<cv::Point> polygon;
    for (const auto& c : corners)
      polygon.emplace_back(int(std::lround(c.x)), int(std::lround(c.y)));
    cv::fillConvexPoly(image, polygon, obstacle, cv::LINE_AA);
  }
  std::vector<cv::Point> line;
  for (const auto& p : world.route.points()) {
    const cv::Point2d q = to_px(p);
    line.emplace_back(int(std::lround(q.x)), int(std::lround(q.y)));
  }
  cv::polylines(image, line, false, cv::Scalar(30, 60, 220), 2, cv::LINE_AA);
  cv::circle(image, to_px(world.route.PointAt(0)), 5, cv::Scalar(250, 250, 250), cv::FILLED);

  robot::RgbImage out(width, height);
  std::memcpy(out.pixels.data(), image.data, out.pixels.size());
  return out;
}

}  // namespace

nlohmann::json RunWorld(const WorldRequest& request) {
  // Load, override the seed, generate (timed).
  scenes::WorldDescription description =
      scenes::LoadWorldDescription(scenes::ResolveWorldFile(request.scene));
  if (request.seed) description.seed = *request.seed;
  const auto start = std::chrono::steady_clock::now();
  const scenes::GeneratedWorld world = scenes::GenerateWorld(description, request.out);
  const double generate_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  // Check the route and report.
  const scenes::DrivabilityReport report = scenes::CheckDrivability(world, {});
  nlohmann::json result = {{"name", world.name},
                           {"seed", description.seed},
                           {"route_length_m", report.length_m},
                           {"route_closed", world.route_closed},
                           {"objects", world.object_count},
                           {"obstacles", world.obstacles.size()},
                           {"terrain", world.terrain.has_value()},
                           {"min_clearance_m", report.min_clearance_m},
                           {"nearest_obstacle", report.nearest_obstacle},
                           {"max_grade_deg", report.max_grade_deg},
                           {"max_cross_slope_deg", report.max_cross_slope_deg},
                           {"max_curvature_per_m", report.max_curvature_per_m},
                           {"drivable", report.drivable()},
                           {"problems", report.problems},
                           {"generate_ms", generate_ms}};
  WritePng(request.out / "map.png", DrawMap(world, 4.0));
  WriteFileAtomically(request.out / "world.json", result.dump(2) + "\n");
  return result;
}

}  // namespace vtrb::scenarios
