#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "localization/map/pose_graph.h"
#include "localization/matching/descriptor_matcher.h"
#include "localization/matching/match_refinement.h"
#include "localization/navigator/localizer_settings.h"
#include "localization/pose/point_alignment.h"
#include "robot/stereo_rig.h"

namespace vtrb::localization {

/// Outcome of localizing one live keyframe against the taught path; a failure is a value.
struct LocalizationResult {
  bool success = false;  ///< false: fewer than min_inliers at every candidate vertex
  VertexId vertex;       ///< the taught vertex it was localized against (best inliers)
  Pose3 T_vertex_live = Pose3::Identity();  ///< live vehicle frame in the vertex's vehicle frame
  int matches = 0;                          ///< descriptor matches at `vertex`
  int inliers = 0;     ///< live keypoints among the RANSAC inliers (each counted once)
  int candidates = 0;  ///< vertices tried
};

/// Localizes live keyframes against the teach run of a map. The window is the taught vertex
/// nearest the prior estimate and a few vertices ahead and behind. The live features are matched
/// to each window vertex's features (guided by the prior: map landmarks projected into the live
/// image, or unguided). Then, by default, the matches of the whole window are pooled with their
/// landmarks moved into the nearest vertex's frame through the teach poses, and one RANSAC + SVD
/// estimates the pose, reported from the taught vertex nearest it: landmarks seen from several
/// vertices all vote for it, while matches that only agree with "no motion from whichever vertex"
/// (same-pixel matches on a flat road) split their votes across the window. With `joint_window`
/// false, each vertex is aligned on its own and the one with the most inliers wins. Live features
/// that carry a descriptor field (learned) have their matches refined before the alignment
/// (match_refinement.h): each match's live point moves to the pixel near the matched keypoint
/// whose descriptor agrees best with the taught one, and its landmark is read from stereo there.
/// With `rematch_radius_px` > 0, a successful estimate is used as the prior of a second, guided
/// pass (each taught landmark matched among the live keypoints near where the estimate puts it),
/// and the pass with more inliers is reported: the first pass competes every live keypoint with
/// every taught one, the second only the few that the estimate leaves near each other.
class Localizer {
 public:
  struct Config {
    int search_vertices = 3;         ///< candidates this many vertices ahead and behind, >= 0
    double guided_radius_px = 40.0;  ///< guided matching radius, pixels, > 0
    bool joint_window = true;        ///< one RANSAC on the window's pooled matches
    /// > 0: a second pass guided by the first's estimate within this radius (pixels); 0: off.
    double rematch_radius_px = 0.0;
    /// Refinement of the matches of live features with a descriptor field; radius 0: off.
    MatchRefinementConfig refinement;
    DescriptorMatcher::Config matcher;
    RansacPoseEstimator::Config ransac{.iterations = 1000,
                                       .inlier_tolerance_m = 0.15,
                                       .stop_inlier_ratio = 0.9,
                                       .min_inliers = 6,
                                       .seed = 11};
  };

  /// `map` must outlive the localizer; its teach run must be non-empty. Throws vtrb::InputError
  /// naming the field when a value is out of range, or when the map has no teach run.
  Localizer(const PoseGraph& map, const robot::StereoRig& rig, const Config& config);

  /// Localizes `live` given the prior T_map_live (map frame = the first taught vertex's vehicle
  /// frame). `near_index` narrows the search for the nearest vertex to +-2 search windows around
  /// it (empty: all taught vertices). `guided`: match within the radius of the prior's
  /// predictions; otherwise match against all of a vertex's features.
  LocalizationResult Localize(const StereoFeatures& live, const Pose3& T_map_live_prior,
                              std::optional<std::uint32_t> near_index, bool guided) const;

  /// Index of the taught vertex nearest `position_map` (metres, map frame, planar distance).
  std::uint32_t NearestVertex(const Eigen::Vector3d& position_map,
                              std::optional<std::uint32_t> near_index) const;
  /// Poses of the taught vertices in the map frame, T_map_vertex.
  const std::vector<Pose3>& T_map_vertices() const { return T_map_vertex_; }
  const Config& config() const { return config_; }

 private:
  /// One pass: match (guided within `radius_px`, or unguided), refine, align.
  LocalizationResult Pass(const StereoFeatures& live, const Pose3& T_map_live_prior,
                          std::optional<std::uint32_t> near_index, bool guided,
                          double radius_px) const;
  /// Matches of the live features to the features of taught vertex `index`.
  Matches MatchVertex(const StereoFeatures& live, const Pose3& T_map_live_prior, int index,
                      bool guided, double radius_px) const;

  const PoseGraph& map_;
  robot::StereoRig rig_;
  Config config_;
  DescriptorMatcher matcher_;
  RansacPoseEstimator ransac_;
  std::vector<Pose3> T_map_vertex_;
};

/// The localizer's config for features of `feature_kind` with `settings` applied: the kind's
/// matcher (MatcherConfigFor) unless the settings name a ratio, the rest as Config's defaults.
Localizer::Config LocalizerConfigFor(const LocalizerSettings& settings,
                                     std::string_view feature_kind);

}  // namespace vtrb::localization
