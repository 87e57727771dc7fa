#pragma once

#include "localization/features/features.h"
#include "localization/stereo/stereo_matcher.h"
#include "robot/stereo_rig.h"

namespace vtrb::localization {

/// Lifts the left image's features to 3D: each keypoint's disparity from `disparity` gives its
/// landmark in the left camera frame (inverse stereo model), then in the vehicle frame through
/// rig.T_vehicle_left() (metres). Keypoints without a valid disparity, or with a depth outside the
/// matcher's valid range, are dropped together with their score and descriptor row. Features with
/// a descriptor field keep it, and get `landmark_at` on a copy of `disparity`.
StereoFeatures MakeStereoFeatures(const Features& features, const DisparityMap& disparity,
                                  const StereoMatcher& matcher, const robot::StereoRig& rig);

}  // namespace vtrb::localization
