#pragma once

#include <deque>
#include <optional>
#include <vector>

#include "localization/map/pose_graph.h"
#include "localization/navigator/localizer.h"
#include "localization/navigator/prior_check.h"
#include "localization/vo/visual_odometry.h"
#include "robot/stereo_rig.h"

namespace vtrb::localization {

/// Where the vehicle is relative to the taught path, from the navigator's estimate.
struct PathState {
  double distance_along_m = 0.0;  ///< arc length of the nearest point of the taught path
  double lateral_error_m = 0.0;   ///< signed distance from the path, positive = left of it
  /// Vehicle yaw minus the taught vehicle yaw there, in (-pi, pi], positive = counter-clockwise.
  double heading_error_rad = 0.0;
  double curvature_per_m = 0.0;  ///< path curvature there, 1/m, positive = turning left
  bool localized = false;        ///< the last localization attempt succeeded (false: driving on VO)
  double vo_distance_since_localization_m = 0.0;  ///< driven on VO since the last success
  int attempts = 0;                               ///< localization attempts (one per live keyframe)
  int failures = 0;        ///< attempts with fewer than min_inliers, or refused by the prior check
  int refused = 0;         ///< successful matches refused: too far from the VO-propagated prior
  int guided_retries = 0;  ///< guided retries of lost unguided matches (guided_retry_vo_m)
  int guided_retries_taken = 0;  ///< of them, those taken (agreeing, or confirmed later)
  VertexId vertex;  ///< the taught vertex of the last localization attempt (not refused)
  Pose3 T_map_vehicle = Pose3::Identity();  ///< the estimate, map frame
};

/// What one VO update did in the navigator.
struct NavigatorUpdate {
  PathState state;
  std::optional<LocalizationResult> localization;  ///< set at a live keyframe
  bool refused = false;  ///< the localization succeeded but was refused by the prior check
  /// The localization reported was matched guided by the prior (PriorCheckConfig::guided_vo_m,
  /// or a guided retry's answer, guided_retry_vo_m).
  bool guided = false;
  bool retry = false;  ///< it is a guided retry's answer (guided_retry_vo_m); guided is set too
  /// A refused one taken as confirmed by a waiting one: a reacquisition, or the first
  /// localization of a repeat with PriorCheckConfig::reacquire_distance_m > 0.
  bool reacquired = false;
  /// At a live keyframe: its VO-propagated pose before the localization (the prior), in the frame
  /// of the vertex it was localized against (`localization->vertex`), as `T_vertex_live` is.
  Pose3 T_vertex_prior = Pose3::Identity();
};

/// The repeat-mode estimator: propagates the estimate with VO, localizes each new live keyframe
/// against the taught vertex nearest the estimate (guided by the VO-propagated prior once
/// localized, and checked against that prior), and reports the pose relative to the taught path.
class Navigator {
 public:
  struct Config {
    Localizer::Config localizer;
    /// Half-length of the arc over which path curvature is measured, metres.
    double curvature_half_window_m = 1.0;
    PriorCheckConfig prior_check;
  };

  /// `map` must outlive the navigator. Throws vtrb::InputError when a value is out of range or
  /// the map's teach run has fewer than 2 vertices.
  Navigator(const PoseGraph& map, const robot::StereoRig& rig, const Config& config);

  /// Starts a repeat at the estimate T_map_vehicle (map frame = first taught vertex's vehicle
  /// frame). Not yet localized: the first attempt matches unguided.
  void Start(const Pose3& T_map_vehicle);

  /// Takes one VO update (in order, from a VisualOdometry started at the same frame as Start).
  NavigatorUpdate Update(const VoUpdate& vo);

  /// The state now.
  const PathState& state() const { return state_; }
  /// The taught path's geometry for an arbitrary map-frame pose (without changing the state).
  PathState Relate(const Pose3& T_map_vehicle) const;

 private:
  Config config_;
  Localizer localizer_;
  std::vector<Eigen::Vector2d> path_;  ///< taught vertex positions, map frame x, y
  std::vector<double> path_distance_;  ///< arc length at each vertex
  std::vector<double> path_yaw_;       ///< taught vehicle heading at each vertex, map frame
  Pose3 T_map_keyframe_ = Pose3::Identity();
  PathState state_;
  bool ever_localized_ = false;
  /// A refused localization waiting to be confirmed by a later one (re-acquisition).
  struct Candidate {
    Pose3 T_map_estimate;  ///< what it said
    Pose3 T_map_prior;     ///< the VO-propagated pose it was refused against
    double vo_m;           ///< vo_distance_m_ then
  };
  /// The refused localizations waiting, oldest first: the last one (reacquire_distance_m 0), or
  /// those of the last 4 reacquire_distance_m of VO travel.
  std::deque<Candidate> waiting_;
  /// A correction taken, for the window check (correction_window_m).
  struct Correction {
    Eigen::Vector2d move;  ///< the estimate minus the prior, map x, y
    double slack_m;        ///< its correction_per_vo_m x distance on VO then
    double vo_m;           ///< vo_distance_m_ then
  };
  /// The corrections taken over the last correction_window_m of VO travel, oldest first.
  std::deque<Correction> corrections_;
  double vo_distance_m_ = 0.0;  ///< VO travel since Start
  /// vo_distance_m_ at the last localization taken that was not a guided retry's answer.
  double unretried_vo_m_ = 0.0;

  /// A keyframe's localization as the prior check judged it.
  struct Attempt {
    LocalizationResult result;
    Pose3 T_map_estimate = Pose3::Identity();
    bool guided = false;     ///< matched guided by the prior
    bool retry = false;      ///< a guided retry's answer
    bool refused = false;    ///< not taken: it disagrees with the prior (or waits to be confirmed)
    bool confirmed = false;  ///< refused, yet confirmed by a waiting one: a reacquisition
  };
  /// Localizes a keyframe against the map, matched again guided by the prior where the check
  /// allows, and judges the answer against the prior.
  Attempt LocalizeKeyframe(const StereoFeatures& features);
  /// The refused localizations waiting for confirmation, after `attempt`; a confirmed one is taken.
  void UpdateWaiting(Attempt& attempt);
  /// Takes a successful, unrefused localization: the keyframe estimate moves to it.
  void Take(const Attempt& attempt, const Pose3& T_map_prior);

  double HeadingAt(double distance_m) const;
  /// How far a localized keyframe pose moves the VO-propagated one in the ground plane (map x, y).
  Eigen::Vector2d PlanarMove(const Pose3& T_map_estimate) const;
  /// Whether a localized keyframe pose moves the VO-propagated one by at most base_m and turns it
  /// by at most base_deg, each widened by the check's per-metre-on-VO terms times on_vo_m.
  bool WithinCorrection(const Pose3& T_map_estimate, double base_m, double base_deg,
                        double on_vo_m) const;
  /// Whether a localized keyframe pose is within the correction bound of the VO-propagated one,
  /// alone and with the window's corrections.
  bool AgreesWithPrior(const Pose3& T_map_estimate) const;
  /// T_map_estimate turned back towards the prior's heading, keeping heading_gain of the turn.
  Pose3 WithHeadingBlended(const Pose3& T_map_prior, const Pose3& T_map_estimate) const;
  /// Whether a correction to T_map_estimate keeps the window's sum within its bound.
  bool WithinWindow(const Pose3& T_map_estimate) const;
  /// Whether a refused localization may be taken as a reacquisition (the reacquisition bound).
  bool MayReacquire(const Pose3& T_map_estimate) const;
  /// A refused localization that a waiting one, moved by VO's motion since, lands on: a
  /// reacquisition (and MayReacquire).
  bool ConfirmedByWaiting(const Pose3& T_map_estimate) const;
  /// Whether two poses agree within reacquire_tolerance_m and 2 deg.
  bool WithinTolerance(const Pose3& a, const Pose3& b) const;
};

}  // namespace vtrb::localization
