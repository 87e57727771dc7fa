#include "localization/stereo/stereo_front_end.h"

#include <chrono>

namespace vtrb::localization {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

StereoFrontEnd::StereoFrontEnd(const robot::StereoRig& rig, const Config& config)
    : rig_(rig),
      matcher_(rig, config.matcher),
      keypoints_with_depth_(config.keypoints_with_depth),
      vo_extractor_(MakeFeatureExtractor(config.vo)) {
  if (config.localization) localization_extractor_ = MakeFeatureExtractor(*config.localization);
}

StereoFeatures StereoFrontEnd::Process(const robot::StereoFrame& frame) {
  // Disparity and where keypoints may lie.
  auto start = std::chrono::steady_clock::now();
  disparity_ = matcher_.Match(frame.left, frame.right);
  mask_ = keypoints_with_depth_ ? matcher_.DepthMask(disparity_) : cv::Mat();
  timing_.stereo_ms = MillisecondsSince(start);

  // VO's features, lifted to landmarks.
  start = std::chrono::steady_clock::now();
  const Features features = vo_extractor_->Extract(frame.left, mask_);
  timing_.extract_ms = MillisecondsSince(start);
  return MakeStereoFeatures(features, disparity_, matcher_, rig_);
}

StereoFeatures StereoFrontEnd::ForLocalization(const robot::StereoFrame& frame,
                                               StereoFeatures vo_features) const {
  if (!localization_extractor_) return vo_features;
  return FeaturesOf(*localization_extractor_, frame);
}

StereoFeatures StereoFrontEnd::FeaturesOf(const FeatureExtractor& extractor,
                                          const robot::StereoFrame& frame) const {
  return MakeStereoFeatures(extractor.Extract(frame.left, mask_), disparity_, matcher_, rig_);
}

}  // namespace vtrb::localization
