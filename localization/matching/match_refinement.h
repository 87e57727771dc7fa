#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "localization/features/features.h"

namespace vtrb::localization {

/// Moves matches off the keypoint grid of learned features. Learned keypoints sit one per window
/// of the network's input (16x16; 32x32 image pixels for the shipped half-size model), at nearly
/// the same spot of each window on weak texture, so the live keypoint nearest
/// in descriptor space is often the one at the taught keypoint's own pixel: on a flat road the
/// same pixel gives the same landmark, and those matches vote for "no motion". The network was
/// trained to find a keypoint's match among all pixels of the other image; this looks among the
/// pixels near the matched live keypoint, with the same ZNCC softmax on the descriptors' finer
/// levels, and re-reads the landmark from stereo at the soft-argmax.
struct MatchRefinementConfig {
  /// Candidates within this of the live keypoint (a square), image pixels, >= 0: more than half
  /// the keypoint spacing, so that a point between two keypoints is reached from either.
  double radius_px = 20.0;
  double step_px = 2.0;       ///< candidate spacing, image pixels, > 0
  double temperature = 0.01;  ///< softmax temperature on ZNCC, > 0
  /// ZNCC over the descriptors' first this many channel groups (DescriptorField::channel_groups;
  /// 0: all). For learned descriptors the three finest encoder levels: their receptive fields are
  /// small enough to follow the image content, while the deeper levels, which see most of the
  /// image, are alike at the same pixel of nearby frames.
  int levels = 3;
  /// Matches whose softmax spreads wider than this about its mean (RMS, pixels) are dropped as
  /// ambiguous (0: none).
  double max_spread_px = 0.0;
};

/// A refined match: the live pixel and its landmark (vehicle frame, metres).
struct RefinedMatch {
  Eigen::Vector2f pixel;
  Eigen::Vector3d landmark_vehicle;
};

/// Throws vtrb::InputError naming the field when a value is out of range.
void CheckMatchRefinementConfig(const MatchRefinementConfig& config);

/// Refines matches of `live` (it must carry `features.field` and `landmark_at`): match i joins
/// live keypoint live_index[i] with the taught descriptor taught_descriptors.row(i) (CV_32F, the
/// live descriptors' length). Returns one entry per match, empty where stereo has no landmark at
/// the refined pixel. Candidates outside the image are skipped.
std::vector<std::optional<RefinedMatch>> RefineMatches(const StereoFeatures& live,
                                                       const std::vector<int>& live_index,
                                                       const cv::Mat& taught_descriptors,
                                                       const MatchRefinementConfig& config);

}  // namespace vtrb::localization
