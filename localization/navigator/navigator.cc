#include "localization/navigator/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "robot/util/angle.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {

Navigator::Navigator(const PoseGraph& map, const robot::StereoRig& rig, const Config& config)
    : config_(config), localizer_(map, rig, config.localizer) {
  if (!(config.curvature_half_window_m > 0.0)) {
    throw InputError("navigator: field 'curvature_half_window_m' must be > 0");
  }
  // The taught path: vertex positions, dropping repeats of the same place (a stopped teach).
  for (const Pose3& T_map_vertex : localizer_.T_map_vertices()) {
    const Eigen::Vector2d point = T_map_vertex.translation().head<2>();
    if (!path_.empty() && (point - path_.back()).norm() < 1e-6) continue;
    path_distance_.push_back(path_.empty() ? 0.0
                                           : path_distance_.back() + (point - path_.back()).norm());
    path_.push_back(point);
    path_yaw_.push_back(YawOf(T_map_vertex));
  }
  if (path_.size() < 2) throw InputError("navigator: the taught path needs >= 2 distinct vertices");
  const PriorCheckConfig& check = config.prior_check;
  if (!std::isfinite(check.max_correction_m) || !(check.correction_per_vo_m >= 0.0) ||
      !std::isfinite(check.correction_per_vo_m) || !std::isfinite(check.max_correction_deg) ||
      !(check.correction_per_vo_deg >= 0.0) || !std::isfinite(check.correction_per_vo_deg) ||
      !(check.reacquire_tolerance_m >= 0.0) || !std::isfinite(check.reacquire_tolerance_m) ||
      !(check.reacquire_distance_m >= 0.0) || !std::isfinite(check.reacquire_distance_m) ||
      !std::isfinite(check.reacquire_max_m) || !(check.reacquire_max_deg > 0.0) ||
      !std::isfinite(check.reacquire_max_deg) || !(check.guided_vo_m >= 0.0) ||
      !std::isfinite(check.guided_vo_m) || !(check.guided_retry_vo_m >= 0.0) ||
      !std::isfinite(check.guided_retry_vo_m) || !(check.correction_window_m >= 0.0) ||
      !std::isfinite(check.correction_window_m)) {
    throw InputError(
        "navigator: fields 'max_correction_m', 'correction_per_vo_m' (>= 0), "
        "'max_correction_deg', 'correction_per_vo_deg' (>= 0), 'reacquire_tolerance_m' (>= 0), "
        "'reacquire_distance_m' (>= 0), 'reacquire_max_m', 'reacquire_max_deg' (> 0), "
        "'guided_vo_m' (>= 0), 'guided_retry_vo_m' (>= 0) and 'correction_window_m' (>= 0) must "
        "be finite");
  }
  if (!(check.heading_gain > 0.0 && check.heading_gain <= 1.0)) {
    throw InputError("navigator: field 'heading_gain' must be in (0, 1]");
  }
}

bool Navigator::WithinTolerance(const Pose3& a, const Pose3& b) const {
  const Pose3 difference = a.inverse() * b;
  return difference.translation().norm() <= config_.prior_check.reacquire_tolerance_m &&
         Eigen::AngleAxisd(difference.linear()).angle() <= 2.0 * std::numbers::pi / 180.0;
}

Eigen::Vector2d Navigator::PlanarMove(const Pose3& T_map_estimate) const {
  return (T_map_estimate.translation() - T_map_keyframe_.translation()).head<2>();
}

bool Navigator::WithinCorrection(const Pose3& T_map_estimate, double base_m, double base_deg,
                                 double on_vo_m) const {
  const PriorCheckConfig& check = config_.prior_check;
  double move_m = 0.0;
  double angle = 0.0;
  if (check.planar) {
    move_m = PlanarMove(T_map_estimate).norm();
    angle = std::abs(WrapAngle(YawOf(T_map_estimate) - YawOf(T_map_keyframe_)));
  } else {
    const Pose3 correction = T_map_keyframe_.inverse() * T_map_estimate;
    move_m = correction.translation().norm();
    angle = Eigen::AngleAxisd(correction.linear()).angle();
  }
  const double bound_m = base_m + check.correction_per_vo_m * on_vo_m;
  const double bound_deg = base_deg + check.correction_per_vo_deg * on_vo_m;
  return move_m <= bound_m && angle <= bound_deg * std::numbers::pi / 180.0;
}

Pose3 Navigator::WithHeadingBlended(const Pose3& T_map_prior, const Pose3& T_map_estimate) const {
  // The part of the turn from the prior to the estimate that is not taken, undone about the map's
  // vertical at the estimate's position: its tilt and position stay.
  const double turn = WrapAngle(YawOf(T_map_estimate) - YawOf(T_map_prior));
  const double undone = (1.0 - config_.prior_check.heading_gain) * turn;
  Pose3 blended = T_map_estimate;
  blended.linear() = Eigen::AngleAxisd(-undone, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                     T_map_estimate.linear();
  return blended;
}

bool Navigator::AgreesWithPrior(const Pose3& T_map_estimate) const {
  const PriorCheckConfig& check = config_.prior_check;
  if (check.max_correction_m < 0.0 || check.max_correction_deg < 0.0) return true;
  return WithinCorrection(T_map_estimate, check.max_correction_m, check.max_correction_deg,
                          state_.vo_distance_since_localization_m) &&
         WithinWindow(T_map_estimate);
}

bool Navigator::WithinWindow(const Pose3& T_map_estimate) const {
  const PriorCheckConfig& check = config_.prior_check;
  if (check.correction_window_m <= 0.0) return true;
  Eigen::Vector2d sum = PlanarMove(T_map_estimate);
  double bound_m =
      check.max_correction_m + check.correction_per_vo_m * state_.vo_distance_since_localization_m;
  for (const Correction& c : corrections_) {
    if (vo_distance_m_ - c.vo_m > check.correction_window_m) continue;
    sum += c.move;
    bound_m += c.slack_m;
  }
  return sum.norm() <= bound_m;
}

bool Navigator::MayReacquire(const Pose3& T_map_estimate) const {
  const PriorCheckConfig& check = config_.prior_check;
  if (!ever_localized_ || check.reacquire_max_m < 0.0) return true;
  return WithinCorrection(T_map_estimate, check.reacquire_max_m, check.reacquire_max_deg,
                          check.reacquire_max_ignores_retries
                              ? vo_distance_m_ - unretried_vo_m_
                              : state_.vo_distance_since_localization_m);
}

bool Navigator::ConfirmedByWaiting(const Pose3& T_map_estimate) const {
  const double confirm_m = config_.prior_check.reacquire_distance_m;
  return MayReacquire(T_map_estimate) && std::ranges::any_of(waiting_, [&](const Candidate& c) {
           return vo_distance_m_ - c.vo_m >= confirm_m &&
                  WithinTolerance(c.T_map_estimate * c.T_map_prior.inverse() * T_map_keyframe_,
                                  T_map_estimate);
         });
}

void Navigator::Start(const Pose3& T_map_vehicle) {
  T_map_keyframe_ = T_map_vehicle;
  state_ = PathState{};
  state_ = Relate(T_map_vehicle);
  ever_localized_ = false;
  waiting_.clear();
  corrections_.clear();
  vo_distance_m_ = 0.0;
  unretried_vo_m_ = 0.0;
}

double Navigator::HeadingAt(double distance_m) const {
  // The segment that holds `distance_m` (clamped to the path).
  std::size_t segment = 0;
  while (segment + 2 < path_.size() && path_distance_[segment + 1] < distance_m) ++segment;
  // The taught vehicle heading, interpolated between the segment's vertices.
  const double length = path_distance_[segment + 1] - path_distance_[segment];
  const double t = std::clamp((distance_m - path_distance_[segment]) / length, 0.0, 1.0);
  return path_yaw_[segment] + t * WrapAngle(path_yaw_[segment + 1] - path_yaw_[segment]);
}

PathState Navigator::Relate(const Pose3& T_map_vehicle) const {
  PathState relation = state_;
  relation.T_map_vehicle = T_map_vehicle;
  const Eigen::Vector2d position = T_map_vehicle.translation().head<2>();

  // The nearest point of the path's segments.
  double best_squared = std::numeric_limits<double>::infinity();
  std::size_t best_segment = 0;
  double best_t = 0.0;
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    const Eigen::Vector2d segment = path_[i + 1] - path_[i];
    const double t =
        std::clamp((position - path_[i]).dot(segment) / segment.squaredNorm(), 0.0, 1.0);
    const double squared = (path_[i] + t * segment - position).squaredNorm();
    if (squared < best_squared) {
      best_squared = squared;
      best_segment = i;
      best_t = t;
    }
  }

  // Distance along, signed lateral error (left positive), and the heading error against the
  // taught vehicle heading there (smoother than the direction of the short segments).
  const Eigen::Vector2d segment = path_[best_segment + 1] - path_[best_segment];
  const Eigen::Vector2d tangent = segment.normalized();
  const Eigen::Vector2d offset = position - (path_[best_segment] + best_t * segment);
  relation.distance_along_m = path_distance_[best_segment] + best_t * segment.norm();
  relation.lateral_error_m = tangent.x() * offset.y() - tangent.y() * offset.x();
  relation.heading_error_rad =
      WrapAngle(YawOf(T_map_vehicle) - HeadingAt(relation.distance_along_m));

  // Curvature: change of heading over an arc centred there, clamped to the path.
  const double half = config_.curvature_half_window_m;
  const double from = std::max(0.0, relation.distance_along_m - half);
  const double to = std::min(path_distance_.back(), relation.distance_along_m + half);
  relation.curvature_per_m =
      to - from > 1e-6 ? WrapAngle(HeadingAt(to) - HeadingAt(from)) / (to - from) : 0.0;
  return relation;
}

Navigator::Attempt Navigator::LocalizeKeyframe(const StereoFeatures& features) {
  Attempt a;
  a.guided = ever_localized_ && (state_.localized || state_.vo_distance_since_localization_m <
                                                         config_.prior_check.guided_vo_m);
  const auto localize = [&](bool guided_by_prior) {
    return localizer_.Localize(features, T_map_keyframe_,
                               ever_localized_ ? std::optional(state_.vertex.index) : std::nullopt,
                               guided_by_prior);
  };
  const auto estimate_of = [&](const LocalizationResult& localization) {
    return localizer_.T_map_vertices()[localization.vertex.index] * localization.T_vertex_live;
  };
  a.result = localize(a.guided);
  ++state_.attempts;
  a.T_map_estimate = estimate_of(a.result);
  // Before the first success the prior is only the start guess: nothing to check against, so the
  // first is taken as it comes, or, with a confirmation distance, waits for one.
  const double confirm_m = config_.prior_check.reacquire_distance_m;
  a.refused =
      a.result.success && (ever_localized_ ? !AgreesWithPrior(a.T_map_estimate) : confirm_m > 0.0);
  // A refused one is taken after all when a waiting refused localization, moved by VO's motion
  // since, lands on it: the one just before (confirm_m 0), or one confirm_m to 4 confirm_m of VO
  // travel back; and, with a reacquisition bound, not far beyond what VO can have drifted.
  a.confirmed = a.refused && ConfirmedByWaiting(a.T_map_estimate);
  // An unguided match that lost the place, near enough to the last localization taken: matched
  // again guided by the prior, and taken if that answer agrees with it; or, refused where the
  // unguided match found nothing, standing for the keyframe with guided_retry_reacquires.
  if (!a.guided && ever_localized_ && (!a.result.success || (a.refused && !a.confirmed)) &&
      state_.vo_distance_since_localization_m < config_.prior_check.guided_retry_vo_m) {
    const bool unguided_found_nothing = !a.result.success;
    const LocalizationResult retry = localize(true);
    const Pose3 T_map_retry = estimate_of(retry);
    ++state_.guided_retries;
    const bool agrees = retry.success && AgreesWithPrior(T_map_retry);
    if (agrees ||
        (retry.success && unguided_found_nothing && config_.prior_check.guided_retry_reacquires)) {
      a.result = retry;
      a.T_map_estimate = T_map_retry;
      a.refused = !agrees;
      a.confirmed = a.refused && ConfirmedByWaiting(a.T_map_estimate);
      a.guided = true;
      a.retry = true;
    }
  }
  return a;
}

void Navigator::UpdateWaiting(Attempt& a) {
  const double confirm_m = config_.prior_check.reacquire_distance_m;
  if (a.refused) {
    if (a.confirmed) {
      a.refused = false;
      waiting_.clear();
    } else {
      if (confirm_m == 0.0) waiting_.clear();  // only the one just before counts
      waiting_.push_back({a.T_map_estimate, T_map_keyframe_, vo_distance_m_});
      while (vo_distance_m_ - waiting_.front().vo_m > 4.0 * confirm_m) waiting_.pop_front();
    }
  } else if (a.result.success || confirm_m == 0.0) {
    // Taken: the wait ends. A plain failure ends it too ("in a row"), unless confirmations are
    // over a distance, along which failures come and go.
    waiting_.clear();
  }
}

void Navigator::Take(const Attempt& a, const Pose3& T_map_prior) {
  Pose3 T_map_estimate = a.T_map_estimate;
  if (ever_localized_ && !a.confirmed && config_.prior_check.heading_gain < 1.0) {
    T_map_estimate = WithHeadingBlended(T_map_prior, T_map_estimate);
  }
  // The window of corrections: a reacquisition or the first localization starts a new one,
  // without its own move (which no bound checked).
  const double window_m = config_.prior_check.correction_window_m;
  if (a.confirmed || !ever_localized_) {
    corrections_.clear();
  } else if (window_m > 0.0) {
    corrections_.push_back(
        {PlanarMove(T_map_estimate),
         config_.prior_check.correction_per_vo_m * state_.vo_distance_since_localization_m,
         vo_distance_m_});
    while (vo_distance_m_ - corrections_.front().vo_m > window_m) corrections_.pop_front();
  }
  T_map_keyframe_ = T_map_estimate;
  if (!a.retry) unretried_vo_m_ = vo_distance_m_;
  state_.localized = true;
  state_.vo_distance_since_localization_m = 0.0;
  ever_localized_ = true;
}

NavigatorUpdate Navigator::Update(const VoUpdate& vo) {
  NavigatorUpdate update;
  state_.vo_distance_since_localization_m += vo.T_previous_live.translation().norm();
  vo_distance_m_ += vo.T_previous_live.translation().norm();

  // A live keyframe: move the keyframe estimate with VO, then localize it against the path.
  if (vo.keyframe) {
    T_map_keyframe_ = T_map_keyframe_ * vo.keyframe->T_previous_keyframe;
    const Pose3 T_map_prior = T_map_keyframe_;
    Attempt a = LocalizeKeyframe(vo.keyframe->features);
    UpdateWaiting(a);
    if (a.retry && !a.refused) ++state_.guided_retries_taken;
    if (a.refused) {
      ++state_.refused;  // the search stays around the last vertex
    } else {
      state_.vertex = a.result.vertex;
    }
    if (a.result.success && !a.refused) {
      Take(a, T_map_prior);
    } else {
      ++state_.failures;
      state_.localized = false;
    }
    update.localization = a.result;
    update.refused = a.refused;
    update.guided = a.guided;
    update.retry = a.retry;
    update.reacquired = a.confirmed;
    update.T_vertex_prior =
        localizer_.T_map_vertices()[a.result.vertex.index].inverse() * T_map_prior;
  }

  // The live estimate and its relation to the path.
  state_ = Relate(T_map_keyframe_ * vo.T_keyframe_live);
  update.state = state_;
  return update;
}

}  // namespace vtrb::localization
