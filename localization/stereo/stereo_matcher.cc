#include "localization/stereo/stereo_matcher.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

void Require(bool ok, const char* field, const char* allowed) {
  if (!ok) throw InputError(std::string("stereo: field '") + field + "' must be " + allowed);
}

cv::Mat Grey(const robot::RgbImage& image) {
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

}  // namespace

StereoMatcher::StereoMatcher(const robot::StereoRig& rig, const Config& config)
    : rig_(rig), config_(config) {
  Require(config.num_disparities >= 16 && config.num_disparities % 16 == 0, "num_disparities",
          "a positive multiple of 16");
  Require(config.block_size >= 1 && config.block_size % 2 == 1 && config.block_size <= 31,
          "block_size", "odd, in [1, 31]");
  Require(config.p2 > config.p1 && config.p1 >= 0, "p2", "> p1 >= 0");
  Require(config.uniqueness_ratio >= 0 && config.uniqueness_ratio <= 100, "uniqueness_ratio",
          "in [0, 100]");
  Require(config.min_depth_m > 0 && config.max_depth_m > config.min_depth_m, "max_depth_m",
          "> min_depth_m > 0");
}

DisparityMap StereoMatcher::Match(const robot::RgbImage& left, const robot::RgbImage& right) const {
  Require(left.width == rig_.width() && left.height == rig_.height() && right.width == left.width &&
              right.height == left.height,
          "images", "the rig's size in both eyes");
  // SGBM gives fixed-point disparities (x16).
  const auto sgbm = cv::StereoSGBM::create(0, config_.num_disparities, config_.block_size,
                                           config_.p1, config_.p2, config_.disp12_max_diff,
                                           config_.pre_filter_cap, config_.uniqueness_ratio,
                                           config_.speckle_window_size, config_.speckle_range);
  cv::Mat fixed_point;
  sgbm->compute(Grey(left), Grey(right), fixed_point);
  DisparityMap map;
  fixed_point.convertTo(map.disparity, CV_32F, 1.0 / 16.0);
  return map;
}

bool StereoMatcher::PointAt(const DisparityMap& map, double u, double v,
                            Eigen::Vector3d& point) const {
  const int col = static_cast<int>(std::lround(u));
  const int row = static_cast<int>(std::lround(v));
  if (col < 0 || row < 0 || col >= map.disparity.cols || row >= map.disparity.rows) return false;
  const float disparity = map.disparity.at<float>(row, col);
  if (!(disparity > 0.0f)) return false;
  point = rig_.Triangulate({.u = u, .v = v, .disparity = disparity});
  return point.z() >= config_.min_depth_m && point.z() <= config_.max_depth_m;
}

cv::Mat StereoMatcher::DepthMask(const DisparityMap& map) const {
  cv::Mat mask(map.disparity.size(), CV_8UC1, cv::Scalar(0));
  Eigen::Vector3d point;
  for (int row = 0; row < mask.rows; ++row) {
    std::uint8_t* out = mask.ptr<std::uint8_t>(row);
    for (int col = 0; col < mask.cols; ++col) {
      if (PointAt(map, col, row, point)) out[col] = 255;
    }
  }
  return mask;
}

}  // namespace vtrb::localization
