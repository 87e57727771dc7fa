#pragma once
// The localizer's settings that scenario files (`run`) and comparison files (`compare`) share,
// by the same keys at their top level (a small header for configs).

#include <optional>

#include "robot/util/name_value.h"

namespace vtrb::localization {

/// What a scenario or a comparison sets of the localizer (Localizer::Config); LocalizerConfigFor
/// (localizer.h) makes the localizer's config of a feature kind from it.
struct LocalizerSettings {
  /// Lowe's ratio of the descriptor matcher for every feature kind, in (0, 1] (1: no ratio
  /// test); unset: each kind's own (MatcherConfigFor: 0.8 for SIFT and ORB, none for learned).
  std::optional<double> matcher_ratio;
  bool matcher_mutual = true;  ///< the matcher's mutual check
  /// One alignment of the window's pooled matches (Localizer::Config::joint_window), or each
  /// vertex on its own.
  bool joint_window = true;
  /// Refinement of learned matches off the keypoint grid (Localizer::Config::refinement).
  bool refine_matches = true;
  /// A second, guided pass from each successful estimate (Localizer::Config::rematch_radius_px;
  /// pixels, 0: off).
  double rematch_radius_px = 0.0;
  /// Live keypoints among the RANSAC inliers a localization needs to succeed, 3 to 1000 (key
  /// localization_min_inliers; the paper's 6).
  int min_inliers = 6;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(matcher_ratio));
    a->Visit(VTRB_NVP(matcher_mutual));
    a->Visit(VTRB_NVP(joint_window));
    a->Visit(VTRB_NVP(refine_matches));
    a->Visit(VTRB_NVP(rematch_radius_px));
    a->Visit(MakeNameValue("localization_min_inliers", &min_inliers));
  }
  /// Throws vtrb::FieldError naming the field (by its key) when a value is out of range.
  void Validate() const {
    CheckField(!matcher_ratio || (*matcher_ratio > 0 && *matcher_ratio <= 1), "matcher_ratio",
               "in (0, 1]");
    CheckField(rematch_radius_px >= 0 && rematch_radius_px <= 200, "rematch_radius_px",
               "0 (off) or a radius up to 200 px");
    CheckField(min_inliers >= 3 && min_inliers <= 1000, "localization_min_inliers", "3 to 1000");
  }
  bool operator==(const LocalizerSettings&) const = default;
};

}  // namespace vtrb::localization
