#include "localization/stereo/stereo_features.h"

namespace vtrb::localization {

StereoFeatures MakeStereoFeatures(const Features& features, const DisparityMap& disparity,
                                  const StereoMatcher& matcher, const robot::StereoRig& rig) {
  StereoFeatures out;
  out.features.kind = features.kind;
  const bool has_descriptors = features.descriptors.rows == static_cast<int>(features.size());
  std::vector<int> kept;
  kept.reserve(features.size());

  // Keep the keypoints with a valid depth, with their landmark in the vehicle frame.
  for (std::size_t i = 0; i < features.size(); ++i) {
    const Eigen::Vector2f& pixel = features.keypoints[i];
    Eigen::Vector3d p_left;
    if (!matcher.PointAt(disparity, pixel.x(), pixel.y(), p_left)) continue;
    kept.push_back(static_cast<int>(i));
    out.features.keypoints.push_back(pixel);
    out.features.scores.push_back(i < features.scores.size() ? features.scores[i] : 1.0f);
    out.landmarks_vehicle.push_back(rig.T_vehicle_left() * p_left);
  }

  // Per-pixel lookups when the features can sample descriptors anywhere: the landmark at a pixel
  // from a copy of this disparity map.
  if (features.field) {
    out.features.field = features.field;
    out.landmark_at = [disparity = DisparityMap{disparity.disparity.clone()}, matcher,
                       rig](const Eigen::Vector2f& pixel) {
      Eigen::Vector3d p_left;
      if (!matcher.PointAt(disparity, pixel.x(), pixel.y(), p_left)) {
        return std::optional<Eigen::Vector3d>();
      }
      return std::optional<Eigen::Vector3d>(rig.T_vehicle_left() * p_left);
    };
  }

  // The kept descriptor rows, in the same order.
  if (has_descriptors) {
    out.features.descriptors.create(static_cast<int>(kept.size()), features.descriptors.cols,
                                    features.descriptors.type());
    for (std::size_t row = 0; row < kept.size(); ++row) {
      features.descriptors.row(kept[row]).copyTo(
          out.features.descriptors.row(static_cast<int>(row)));
    }
  }
  return out;
}

}  // namespace vtrb::localization
