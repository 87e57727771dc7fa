#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "robot/stereo_frame.h"

namespace vtrb::localization {

/// Sparse features of one (left) image: sub-pixel keypoints with a descriptor and a score each.
struct Features {
  std::string kind;                        ///< extractor name: "sift", "orb", "learned"
  std::vector<Eigen::Vector2f> keypoints;  ///< pixel coordinates (u right, v down), sub-pixel
  std::vector<float> scores;               ///< one per keypoint; larger is better
  cv::Mat descriptors;                     ///< one row per keypoint (CV_32F, or CV_8U for binary)

  std::size_t size() const { return keypoints.size(); }
};

/// Stereo features of a keyframe: each keypoint's 3D landmark from stereo, in the vehicle frame of
/// the frame it was seen in (metres). Keypoints without a valid depth are dropped.
struct StereoFeatures {
  Features features;
  std::vector<Eigen::Vector3d> landmarks_vehicle;  ///< one per keypoint, vehicle frame, metres
};

/// Extracts features from an image. Implementations: SIFT, ORB and the learned network.
class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  /// Features of `image` (8-bit RGB).
  virtual Features Extract(const robot::RgbImage& image) const = 0;
  /// The extractor's name, as used in configs ("sift", "orb", "learned").
  virtual std::string name() const = 0;
};

}  // namespace vtrb::localization
