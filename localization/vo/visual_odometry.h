#pragma once

#include <cstdint>
#include <optional>

#include "localization/features/features.h"
#include "localization/matching/descriptor_matcher.h"
#include "localization/pose/point_alignment.h"
#include "robot/pose.h"

namespace vtrb::localization {

/// A new keyframe made by visual odometry.
struct KeyframeEvent {
  int index = 0;          ///< 0, 1, 2, ... in the order they were made
  std::int64_t t_ns = 0;  ///< capture time of its frame
  /// Pose of the new keyframe in the previous one (identity for the first keyframe).
  Pose3 T_previous_keyframe = Pose3::Identity();
  StereoFeatures features;     ///< its features and landmarks (vehicle frame)
  bool after_failure = false;  ///< made because tracking failed (the relative pose is a guess)
};

/// What one frame gave.
struct VoUpdate {
  std::int64_t t_ns = 0;
  /// Pose of the live vehicle frame in the current keyframe's vehicle frame (after any keyframe
  /// change this frame caused: identity when the live frame became the keyframe).
  Pose3 T_keyframe_live = Pose3::Identity();
  /// Motion since the previous frame, T_previous_live (estimated, or predicted on failure).
  Pose3 T_previous_live = Pose3::Identity();
  int matches = 0;
  int inliers = 0;
  bool tracked = true;  ///< false: VO failed (< failure_inliers) and the motion is predicted
  std::optional<KeyframeEvent> keyframe;  ///< set when this frame became a keyframe
};

/// Stereo visual odometry, frame to keyframe: the live frame's landmarks are matched to the
/// keyframe's by descriptor and aligned by RANSAC + SVD (vehicle frames). A new keyframe is made
/// when the live frame has moved more than `keyframe_translation_m` or `keyframe_rotation_deg`
/// from the keyframe, or has fewer than `keyframe_inliers` inliers (once it has moved
/// `thinning_keyframe_m`). With fewer than
/// `failure_inliers` the frame is not tracked: the motion is predicted, from wheel odometry when
/// the caller gives it, else at constant velocity; the frame becomes the new keyframe (so that
/// tracking restarts from it), and both are flagged. With the odometry check on, so is a frame
/// whose tracked motion disagrees with the wheels'; with odometry scale, a tracked frame's
/// distance from the keyframe is the wheels'.
class VisualOdometry {
 public:
  struct Config {
    double keyframe_translation_m = 0.3;
    double keyframe_rotation_deg = 3.0;
    int keyframe_inliers = 50;
    /// A keyframe for thinning tracking (fewer than keyframe_inliers) only once the live frame is
    /// at least this far from the keyframe, metres; 0: at once. Under twice the inlier tolerance
    /// one motion lies within it of the matches that moved and of those that moved less, or not
    /// at all: all are inliers and the estimate is pulled short. Keyframes made every frame (8 cm
    /// at 0.8 m/s and 10 Hz, against the 0.15 m tolerance) where inliers are few, on a lawn,
    /// measured the travel 4% short (up to 20% without camera noise).
    double thinning_keyframe_m = 0.0;
    int failure_inliers = 15;
    /// With the wheels' motion given: a tracked frame whose motion since the previous frame
    /// differs from the wheels' by more than this (metres, or degrees of rotation) is taken as
    /// not tracked; 0: no check. A few chance inliers in fog can align landmarks a metre off.
    double odometry_check_m = 0.0;
    double odometry_check_deg = 0.0;
    /// With the wheels' motion given: a tracked frame's translation from the keyframe is scaled
    /// to the length the wheels drove since the keyframe. VO gives the rotation and the direction,
    /// the wheels the distance: where inliers are few VO measures travel short (on a lawn, 4%).
    bool odometry_scale = false;
    /// With the wheels' motion given: a tracked frame's heading from the keyframe is the
    /// odometry's (a gyro's, where one steers the wheel odometry); VO keeps the tilt and the
    /// direction of travel. Where inliers are few VO's heading drifts: at dusk 1.8 deg over 30 m,
    /// against a gyro's bias of 0.005 deg/s.
    bool odometry_yaw = false;
    DescriptorMatcher::Config matcher;
    RansacPoseEstimator::Config ransac{.iterations = 300,
                                       .inlier_tolerance_m = 0.15,
                                       .stop_inlier_ratio = 0.9,
                                       .min_inliers = 6,
                                       .seed = 7};
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit VisualOdometry(const Config& config);

  /// Tracks one frame (times strictly increasing). The first frame becomes keyframe 0.
  /// `T_previous_live_odometry`, the wheels' motion since the previous frame, is the prediction
  /// when the frame cannot be tracked (without it: constant velocity).
  VoUpdate Track(std::int64_t t_ns, const StereoFeatures& live,
                 const std::optional<Pose3>& T_previous_live_odometry = std::nullopt);

  /// Number of frames not tracked so far.
  int failures() const { return failures_; }
  const Config& config() const { return config_; }

 private:
  VoUpdate MakeKeyframe(VoUpdate update, const StereoFeatures& live, const Pose3& T_keyframe_live,
                        bool after_failure);

  Config config_;
  DescriptorMatcher matcher_;
  RansacPoseEstimator ransac_;
  std::optional<StereoFeatures> keyframe_;
  int next_keyframe_index_ = 0;
  Pose3 T_keyframe_previous_ = Pose3::Identity();       ///< the previous frame in the keyframe
  Pose3 T_keyframe_live_odometry_ = Pose3::Identity();  ///< the wheels' motion since the keyframe
  /// VO's own estimate of the previous frame in the keyframe (before odometry scale), against which
  /// the odometry check measures this frame's motion.
  Pose3 T_keyframe_previous_measured_ = Pose3::Identity();
  Pose3 T_previous_live_velocity_ = Pose3::Identity();  ///< last frame-to-frame motion
  std::int64_t previous_t_ns_ = 0;
  std::int64_t previous_dt_ns_ = 0;
  int failures_ = 0;
};

/// Weight of a landmark pair for the SVD solver: stereo depth noise grows with range, so nearer
/// pairs count more (1 / max(1 m, range)^2 of the nearer of the two, range from the vehicle
/// origin).
double RangeWeight(const Eigen::Vector3d& source, const Eigen::Vector3d& target);

/// Motion `T` (a frame-to-frame step taken over `from_dt_ns`) scaled to last `to_dt_ns`, at
/// constant velocity (rotation angle and translation scaled alike).
Pose3 ScaleMotion(const Pose3& T, std::int64_t from_dt_ns, std::int64_t to_dt_ns);

}  // namespace vtrb::localization
