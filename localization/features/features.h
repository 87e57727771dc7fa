#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "robot/stereo_frame.h"

namespace vtrb::localization {

/// Descriptors at any pixel of the image that features were extracted from, sampled on demand.
/// Learned features carry one (the network's encoder maps of the image) so that a match can be
/// moved to the pixel whose descriptor agrees best with the other image's keypoint.
class DescriptorField {
 public:
  virtual ~DescriptorField() = default;
  /// One row per pixel (u, v in the image's pixels), of the features' descriptor type: made of
  /// the first `groups` channel groups (0: all, the features' descriptors), normalised over
  /// those channels as the features' descriptors are over all of theirs.
  virtual cv::Mat At(const std::vector<Eigen::Vector2f>& pixels, int groups) const = 0;
  /// The image's size, pixels.
  virtual cv::Size image_size() const = 0;
  /// The descriptor's channels in consecutive groups, finest first: for learned descriptors, the
  /// encoder levels (m, 2m, 4m, 8m and 16m channels).
  virtual std::vector<int> channel_groups() const = 0;
};

/// Sparse features of one (left) image: sub-pixel keypoints with a descriptor and a score each.
struct Features {
  std::string kind;                        ///< extractor name: "sift", "orb", "learned"
  std::vector<Eigen::Vector2f> keypoints;  ///< pixel coordinates (u right, v down), sub-pixel
  std::vector<float> scores;               ///< one per keypoint; larger is better
  cv::Mat descriptors;                     ///< one row per keypoint (CV_32F, or CV_8U for binary)
  /// The image's descriptors at any pixel; empty for classical features. A live frame's only: a
  /// map drops it (it holds the image's encoder maps: 3 MB for the shipped model, 24 MB at m = 16).
  std::shared_ptr<const DescriptorField> field;

  std::size_t size() const { return keypoints.size(); }
};

/// Stereo features of a keyframe: each keypoint's 3D landmark from stereo, in the vehicle frame of
/// the frame it was seen in (metres). Keypoints without a valid depth are dropped.
struct StereoFeatures {
  Features features;
  std::vector<Eigen::Vector3d> landmarks_vehicle;  ///< one per keypoint, vehicle frame, metres
  /// The landmark (vehicle frame, metres) at any pixel of the frame, empty where stereo has no
  /// valid depth there; set together with `features.field`, for the matches it refines.
  std::function<std::optional<Eigen::Vector3d>(const Eigen::Vector2f&)> landmark_at;

  /// Drops the per-pixel lookups (`features.field`, `landmark_at`), as a stored map does.
  void DropDenseLookups() {
    features.field.reset();
    landmark_at = nullptr;
  }
};

/// Extracts features from an image. Implementations: SIFT, ORB and the learned network.
class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  /// Features of `image` (8-bit RGB).
  Features Extract(const robot::RgbImage& image) const { return Extract(image, cv::Mat()); }
  /// Features of `image` with keypoints only where `mask` (CV_8U, the image's size) is non-zero,
  /// at the keypoint's nearest pixel; the keypoint budget is spent there. An empty mask allows
  /// every pixel. Throws vtrb::InputError when a non-empty mask is not CV_8U of the image's size.
  virtual Features Extract(const robot::RgbImage& image, const cv::Mat& mask) const = 0;
  /// The extractor's name, as used in configs ("sift", "orb", "learned").
  virtual std::string name() const = 0;
};

/// Throws vtrb::InputError unless `mask` is empty or CV_8U of `image`'s size.
void CheckKeypointMask(const robot::RgbImage& image, const cv::Mat& mask);

/// Whether a keypoint at (u, v) (pixels) is allowed by `mask`: its nearest pixel is inside the
/// mask and non-zero there; an empty mask allows every keypoint.
bool InKeypointMask(const cv::Mat& mask, double u, double v);

/// Keeps, of `candidates` (indices into `scores`, ascending), the `count` best-scored, ties to the
/// lower index, in ascending order.
void KeepBestScored(std::vector<int64_t>& candidates, const float* scores, int count);

}  // namespace vtrb::localization
