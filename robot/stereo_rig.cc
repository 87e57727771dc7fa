#include "robot/stereo_rig.h"

#include <cmath>
#include <numbers>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::robot {

StereoRig::StereoRig(const Config& config) : config_(config) {
  // Validate the calibration.
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("stereo rig: " + what);
  };
  require(config.width >= 16 && config.width <= 8192, "width must be in [16, 8192] pixels");
  require(config.height >= 16 && config.height <= 8192, "height must be in [16, 8192] pixels");
  require(config.focal_px > 1.0, "focal_px must be > 1 pixel");
  require(config.baseline_m > 0.0 && config.baseline_m < 10.0, "baseline_m must be in (0, 10) m");
  require(config.pitch_down_deg > -90.0 && config.pitch_down_deg < 90.0,
          "pitch_down_deg must be in (-90, 90) degrees");

  // Camera axes in the vehicle frame: z forward pitched down, x to the vehicle's right, y down.
  const double pitch = config.pitch_down_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d z_axis(std::cos(pitch), 0.0, -std::sin(pitch));
  const Eigen::Vector3d x_axis(0.0, -1.0, 0.0);
  const Eigen::Vector3d y_axis = z_axis.cross(x_axis);
  T_vehicle_left_ = Pose3::Identity();
  T_vehicle_left_.linear().col(0) = x_axis;
  T_vehicle_left_.linear().col(1) = y_axis;
  T_vehicle_left_.linear().col(2) = z_axis;
  T_vehicle_left_.translation() = config.left_position_vehicle;
}

double StereoRig::VerticalFovDeg() const {
  return 2.0 * std::atan(0.5 * config_.height / config_.focal_px) * 180.0 / std::numbers::pi;
}

Pose3 StereoRig::T_vehicle_right() const {
  Pose3 T_left_right = Pose3::Identity();
  T_left_right.translation() = Eigen::Vector3d(config_.baseline_m, 0.0, 0.0);
  return T_vehicle_left_ * T_left_right;
}

std::optional<StereoPixel> StereoRig::ProjectLeftCamera(const Eigen::Vector3d& p_left) const {
  if (p_left.z() <= 0.0) return std::nullopt;
  StereoPixel pixel;
  pixel.u = cu() + fu() * p_left.x() / p_left.z();
  pixel.v = cv() + fv() * p_left.y() / p_left.z();
  pixel.disparity = fu() * config_.baseline_m / p_left.z();
  return pixel;
}

std::optional<StereoPixel> StereoRig::ProjectVehicle(const Eigen::Vector3d& p_vehicle) const {
  return ProjectLeftCamera(T_vehicle_left_.inverse() * p_vehicle);
}

Eigen::Vector3d StereoRig::Triangulate(const StereoPixel& pixel) const {
  // p = b / d * [u - cu, (fu / fv) (v - cv), fu]
  const double scale = config_.baseline_m / pixel.disparity;
  return scale * Eigen::Vector3d(pixel.u - cu(), fu() / fv() * (pixel.v - cv()), fu());
}

}  // namespace vtrb::robot
