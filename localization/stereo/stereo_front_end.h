// The stereo front end of one frame: SGBM disparity, the depth mask, features of the left image
// and their landmarks. The closed loop, `vtrbench compare` and `vtrbench bench` run this one
// class.

#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "localization/features/extractor_factory.h"
#include "localization/stereo/stereo_features.h"
#include "localization/stereo/stereo_matcher.h"
#include "robot/stereo_frame.h"
#include "robot/stereo_rig.h"

namespace vtrb::localization {

/// SGBM disparity of a stereo pair, then VO's features of the left image (only where stereo gives
/// a depth when `keypoints_with_depth`) lifted to 3D landmarks; and, when localization uses
/// another extractor, its features of the same frame on the same disparity.
class StereoFrontEnd {
 public:
  struct Config {
    FeatureExtractorConfig vo;  ///< VO's extractor
    /// Localization's extractor when it differs from VO's; empty: localization takes VO's.
    std::optional<FeatureExtractorConfig> localization;
    bool keypoints_with_depth = false;  ///< keypoints only where SGBM gives a disparity
    StereoMatcher::Config matcher;
  };

  /// Wall time of the last Process(), milliseconds.
  struct Timing {
    double stereo_ms = 0.0;   ///< SGBM disparity and the depth mask
    double extract_ms = 0.0;  ///< VO's features of the left image
  };

  /// Throws vtrb::InputError for an unknown or not yet built feature kind.
  StereoFrontEnd(const robot::StereoRig& rig, const Config& config);

  /// Disparity and VO's stereo features of `frame`.
  StereoFeatures Process(const robot::StereoFrame& frame);
  /// Localization's features of the frame last processed: `vo_features` when localization uses
  /// VO's extractor, otherwise extracted now.
  StereoFeatures ForLocalization(const robot::StereoFrame& frame, StereoFeatures vo_features) const;
  /// Another extractor's stereo features of the frame last processed, on its disparity and depth
  /// mask (`frame` must be that frame).
  StereoFeatures FeaturesOf(const FeatureExtractor& extractor,
                            const robot::StereoFrame& frame) const;

  const Timing& last_timing() const { return timing_; }
  /// Disparity of the frame last processed.
  const DisparityMap& disparity() const { return disparity_; }

 private:
  robot::StereoRig rig_;
  StereoMatcher matcher_;
  bool keypoints_with_depth_;
  std::unique_ptr<FeatureExtractor> vo_extractor_;
  std::unique_ptr<FeatureExtractor> localization_extractor_;
  DisparityMap disparity_;
  cv::Mat mask_;  ///< keypoints only where non-zero (empty: anywhere), of the frame last processed
  Timing timing_;
};

}  // namespace vtrb::localization
