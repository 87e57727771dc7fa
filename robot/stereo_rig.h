#pragma once

#include <Eigen/Core>
#include <optional>

#include "robot/pose.h"

namespace vtrb::robot {

/// A point seen by a rectified stereo pair: left-eye pixel and disparity (pixels).
struct StereoPixel {
  double u = 0.0;          ///< column in the left image, pixels (centre of the leftmost pixel = 0)
  double v = 0.0;          ///< row in the left image, pixels (centre of the top pixel = 0)
  double disparity = 0.0;  ///< u_left - u_right, pixels
};

/// Calibration of a rectified stereo camera (Bumblebee-XB3-like) and its mount on the vehicle.
///
/// Camera frames follow the vision convention: x right, y down, z forward (the optical axis). The
/// right eye sits `baseline_m` along +x of the left eye, with the same orientation. Pixel
/// coordinates put the centre of pixel (0, 0) at (0, 0), so a centred principal point is ((width -
/// 1) / 2, (height - 1) / 2).
class StereoRig {
 public:
  struct Config {
    int width = 512;            ///< pixels
    int height = 384;           ///< pixels
    double focal_px = 388.4;    ///< fu = fv, pixels
    double baseline_m = 0.240;  ///< metres between the optical centres
    /// Left eye's optical centre in the vehicle frame (x forward, y left, z up), metres.
    Eigen::Vector3d left_position_vehicle{0.159, 0.120, 1.528};
    double pitch_down_deg = 19.3;  ///< rotation of the optical axis below the vehicle's horizon
  };

  /// Throws vtrb::InputError if a field is out of range.
  explicit StereoRig(const Config& config);

  const Config& config() const { return config_; }
  int width() const { return config_.width; }
  int height() const { return config_.height; }
  double fu() const { return config_.focal_px; }
  double fv() const { return config_.focal_px; }
  double cu() const { return 0.5 * (config_.width - 1); }
  double cv() const { return 0.5 * (config_.height - 1); }
  double baseline() const { return config_.baseline_m; }
  /// Vertical field of view that gives `focal_px` at `height`, degrees.
  double VerticalFovDeg() const;

  /// Pose of the left and right eye in the vehicle frame.
  const Pose3& T_vehicle_left() const { return T_vehicle_left_; }
  Pose3 T_vehicle_right() const;

  /// Projects a point given in the left camera frame (metres). Empty when it is behind the camera
  /// (z <= 0); pixels outside the image are still returned.
  std::optional<StereoPixel> ProjectLeftCamera(const Eigen::Vector3d& p_left) const;
  /// Projects a point given in the vehicle frame (metres).
  std::optional<StereoPixel> ProjectVehicle(const Eigen::Vector3d& p_vehicle) const;
  /// Inverse stereo model: the left-camera-frame point (metres) seen at (u, v) with `disparity` >
  /// 0.
  Eigen::Vector3d Triangulate(const StereoPixel& pixel) const;

 private:
  Config config_;
  Pose3 T_vehicle_left_;
};

}  // namespace vtrb::robot
