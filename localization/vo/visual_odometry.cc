#include "localization/vo/visual_odometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::localization {

double RangeWeight(const Eigen::Vector3d& source, const Eigen::Vector3d& target) {
  const double range = std::max(1.0, std::min(source.norm(), target.norm()));
  return 1.0 / (range * range);
}

namespace {
/// The angle of a pose's rotation, degrees.
double RotationDeg(const Pose3& T) {
  return Eigen::AngleAxisd(T.linear()).angle() * 180.0 / std::numbers::pi;
}
}  // namespace

Pose3 ScaleMotion(const Pose3& T, std::int64_t from_dt_ns, std::int64_t to_dt_ns) {
  if (from_dt_ns <= 0) return Pose3::Identity();
  const double scale = static_cast<double>(to_dt_ns) / static_cast<double>(from_dt_ns);
  const Eigen::AngleAxisd rotation(T.linear());
  Pose3 scaled = Pose3::Identity();
  scaled.linear() = Eigen::AngleAxisd(rotation.angle() * scale, rotation.axis()).toRotationMatrix();
  scaled.translation() = T.translation() * scale;
  return scaled;
}

VisualOdometry::VisualOdometry(const Config& config)
    : config_(config), matcher_(config.matcher), ransac_(config.ransac) {
  auto require = [](bool ok, const char* field, const char* allowed) {
    if (!ok) throw InputError(std::string("vo: field '") + field + "' must be " + allowed);
  };
  require(config.keyframe_translation_m > 0.0, "keyframe_translation_m", "> 0");
  require(config.keyframe_rotation_deg > 0.0, "keyframe_rotation_deg", "> 0");
  require(config.failure_inliers >= config.ransac.min_inliers, "failure_inliers",
          ">= ransac.min_inliers");
  require(config.keyframe_inliers >= config.failure_inliers, "keyframe_inliers",
          ">= failure_inliers");
  require(config.thinning_keyframe_m >= 0.0, "thinning_keyframe_m", ">= 0");
  require(config.odometry_check_m >= 0.0, "odometry_check_m", ">= 0");
  require(config.odometry_check_deg >= 0.0, "odometry_check_deg", ">= 0");
}

VoUpdate VisualOdometry::MakeKeyframe(VoUpdate update, const StereoFeatures& live,
                                      const Pose3& T_keyframe_live, bool after_failure) {
  update.keyframe = KeyframeEvent{.index = next_keyframe_index_++,
                                  .t_ns = update.t_ns,
                                  .T_previous_keyframe = T_keyframe_live,
                                  .features = live,
                                  .after_failure = after_failure};
  update.T_keyframe_live = Pose3::Identity();
  keyframe_ = live;
  T_keyframe_previous_ = Pose3::Identity();
  T_keyframe_live_odometry_ = Pose3::Identity();
  T_keyframe_previous_measured_ = Pose3::Identity();
  return update;
}

VoUpdate VisualOdometry::Track(std::int64_t t_ns, const StereoFeatures& live,
                               const std::optional<Pose3>& T_previous_live_odometry) {
  VoUpdate update;
  update.t_ns = t_ns;

  // The first frame is keyframe 0.
  if (!keyframe_) {
    previous_t_ns_ = t_ns;
    return MakeKeyframe(update, live, Pose3::Identity(), false);
  }
  if (t_ns <= previous_t_ns_) throw InputError("vo: frame times must increase");
  const std::int64_t dt_ns = t_ns - previous_t_ns_;
  if (T_previous_live_odometry)
    T_keyframe_live_odometry_ = T_keyframe_live_odometry_ * *T_previous_live_odometry;

  // Match the live frame to the keyframe and align their landmarks: T_keyframe_live.
  const Matches matches = matcher_.Match(live.features, keyframe_->features);
  std::vector<Eigen::Vector3d> source;
  std::vector<Eigen::Vector3d> target;
  std::vector<double> weights;
  for (const Match& match : matches) {
    source.push_back(live.landmarks_vehicle[match.query]);
    target.push_back(keyframe_->landmarks_vehicle[match.train]);
    weights.push_back(RangeWeight(source.back(), target.back()));
  }
  const PoseEstimate estimate = ransac_.Estimate(source, target, weights);
  update.matches = static_cast<int>(matches.size());
  update.inliers = estimate.success ? estimate.inlier_count : 0;

  // Too few inliers, or a motion the wheels contradict: predict (wheel odometry, else constant
  // velocity) and restart from this frame as a keyframe.
  const Pose3 T_previous_live_measured =
      T_keyframe_previous_measured_.inverse() * estimate.T_target_source;
  const bool contradicted = [&] {
    if (!T_previous_live_odometry || update.inliers < config_.failure_inliers) return false;
    const Pose3 difference = T_previous_live_odometry->inverse() * T_previous_live_measured;
    return (config_.odometry_check_m > 0.0 &&
            difference.translation().norm() > config_.odometry_check_m) ||
           (config_.odometry_check_deg > 0.0 &&
            RotationDeg(difference) > config_.odometry_check_deg);
  }();
  if (update.inliers < config_.failure_inliers || contradicted) {
    ++failures_;
    update.tracked = false;
    update.T_previous_live = T_previous_live_odometry
                                 ? *T_previous_live_odometry
                                 : ScaleMotion(T_previous_live_velocity_, previous_dt_ns_, dt_ns);
    const Pose3 T_keyframe_live = T_keyframe_previous_ * update.T_previous_live;
    previous_t_ns_ = t_ns;
    previous_dt_ns_ = dt_ns;
    T_previous_live_velocity_ = update.T_previous_live;
    return MakeKeyframe(update, live, T_keyframe_live, true);
  }

  // Tracked: keep the frame-to-frame motion for predictions.
  T_keyframe_previous_measured_ = estimate.T_target_source;
  Pose3 T_keyframe_live = estimate.T_target_source;
  if (config_.odometry_yaw && T_previous_live_odometry) {
    const double correction = YawOf(T_keyframe_live_odometry_) - YawOf(T_keyframe_live);
    T_keyframe_live.linear() =
        Eigen::AngleAxisd(correction, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        T_keyframe_live.linear();
  }
  if (config_.odometry_scale && T_previous_live_odometry) {
    const double vo_m = T_keyframe_live.translation().norm();
    if (vo_m > 1e-6) {
      T_keyframe_live.translation() *= T_keyframe_live_odometry_.translation().norm() / vo_m;
    }
  }
  update.T_previous_live = T_keyframe_previous_.inverse() * T_keyframe_live;
  T_previous_live_velocity_ = update.T_previous_live;
  previous_dt_ns_ = dt_ns;
  previous_t_ns_ = t_ns;
  update.T_keyframe_live = T_keyframe_live;
  T_keyframe_previous_ = T_keyframe_live;

  // A new keyframe when far enough from the current one, or when tracking thins out.
  const double translation = T_keyframe_live.translation().norm();
  if (translation > config_.keyframe_translation_m ||
      RotationDeg(T_keyframe_live) > config_.keyframe_rotation_deg ||
      (update.inliers < config_.keyframe_inliers && translation >= config_.thinning_keyframe_m)) {
    return MakeKeyframe(update, live, T_keyframe_live, false);
  }
  return update;
}

}  // namespace vtrb::localization
