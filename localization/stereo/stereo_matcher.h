#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "robot/stereo_frame.h"
#include "robot/stereo_rig.h"

namespace vtrb::localization {

/// Dense disparity of a rectified stereo pair and the 3D points it implies.
struct DisparityMap {
  cv::Mat disparity;  ///< CV_32F, pixels (left minus right column); <= 0 where invalid
};

/// Semi-global block matching (OpenCV SGBM) on a rectified pair, and the inverse stereo model
/// p = b / d [u - cu, (fu / fv)(v - cv), fu] for 3D points in the left camera frame (metres).
class StereoMatcher {
 public:
  /// Defaults are the reference parameters of the deep-learned-features VT&R pipeline.
  struct Config {
    int num_disparities = 48;  ///< search range, pixels (a multiple of 16)
    int block_size = 5;        ///< odd, >= 1
    int pre_filter_cap = 30;
    int uniqueness_ratio = 20;
    int p1 = 200;
    int p2 = 800;
    int speckle_window_size = 200;
    int speckle_range = 1;
    int disp12_max_diff = -1;
    double min_depth_m = 0.1;    ///< nearer points are invalid
    double max_depth_m = 400.0;  ///< farther points are invalid
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  StereoMatcher(const robot::StereoRig& rig, const Config& config);

  /// Disparity of the left image against the right (both 8-bit RGB, same size as the rig's).
  DisparityMap Match(const robot::RgbImage& left, const robot::RgbImage& right) const;

  /// The 3D point (left camera frame, metres) at pixel (u, v) of `map`, sampled at the nearest
  /// pixel; false when the disparity there is invalid or the depth is outside the valid range.
  bool PointAt(const DisparityMap& map, double u, double v, Eigen::Vector3d& point) const;

  /// The pixels of `map` where PointAt gives a point: CV_8U, 255 there and 0 elsewhere. A mask
  /// for FeatureExtractor::Extract, so that keypoints are detected only where stereo gives a
  /// landmark.
  cv::Mat DepthMask(const DisparityMap& map) const;

  const Config& config() const { return config_; }

 private:
  robot::StereoRig rig_;
  Config config_;
};

}  // namespace vtrb::localization
