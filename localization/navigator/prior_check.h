#pragma once

#include "robot/util/name_value.h"

namespace vtrb::localization {

/// The navigator's check of localizations against the VO-propagated prior. Once localized, a
/// localization that moves the prior by more than max_correction_m + correction_per_vo_m x d, or
/// turns it by more than max_correction_deg + correction_per_vo_deg x d, where d is the distance
/// driven on VO since the last success, is refused as a wrong match (a failure): a matcher fooled
/// by places that look alike must not move the estimate. Two refused localizations in a row that
/// agree with each other (their relative pose within reacquire_tolerance_m and 2 deg of VO's motion
/// between them) are taken: the prior, not the localization, was wrong (VO misled by flare, say).
/// Localizations of nearby keyframes see nearly the same image and can repeat the same wrong
/// answer (in fog, 8 cm apart); reacquire_distance_m = d > 0 asks more: a refused localization is
/// taken only when it agrees with an earlier refused one from d to 4 d of VO travel back (wrong
/// ones in between do not end the wait), and so is the first localization of a repeat, which has
/// no prior to be checked against. A localization that waits counts as refused (PathState::refused,
/// `localization_refused` in summaries), the first ones too. Negative max_correction_m: no check.
/// A reacquisition is bounded too when reacquire_max_m >= 0: it may move the prior by at most
/// reacquire_max_m + correction_per_vo_m x d and turn it by at most reacquire_max_deg +
/// correction_per_vo_deg x d. Far beyond what VO and the wheels can have drifted, a consistent
/// answer is a place that looks alike (on a lawn at dusk, 6 m and 60 deg off after 10 m on VO),
/// not a wrong prior. The first localization of a repeat is not bounded.
struct PriorCheckConfig {
  double max_correction_m = 0.3;
  double correction_per_vo_m = 0.05;
  double max_correction_deg = 5.0;
  /// Degrees of turn allowed more per metre on VO (VO's heading drifts too: in fog, by degrees
  /// over tens of metres); 0: a fixed bound.
  double correction_per_vo_deg = 0.0;
  double reacquire_tolerance_m = 0.1;
  /// Travel on VO over which a refused (or the first) localization must be confirmed, metres; 0:
  /// the next agreeing refused one confirms it, and the first is taken unconfirmed.
  double reacquire_distance_m = 0.0;
  /// Bound of a reacquisition's correction at d = 0, metres; < 0: unbounded.
  double reacquire_max_m = -1.0;
  /// Bound of a reacquisition's turn at d = 0, degrees (with reacquire_max_m >= 0).
  double reacquire_max_deg = 10.0;
  /// With reacquire_max_ignores_retries, d in the reacquisition bound is the distance on VO since
  /// the last localization taken that was not a guided retry's answer (guided_retry_vo_m). A
  /// guided retry lands near the prior that guides it, and taking one says little about where
  /// the vehicle is: with the sun ahead, retries taken every few metres, each within 0.15 m of a
  /// prior walking away (0.75 to 1.1 m off), kept d short, and the bound near reacquire_max_m,
  /// while the right answers were refused against that prior.
  bool reacquire_max_ignores_retries = false;
  /// Measure corrections in the ground plane: the horizontal move and the change of heading,
  /// instead of the full 3D move and rotation. On VO and the wheels the estimate's roll, pitch
  /// and height drift (on flat ground at dusk: up to 6 deg, 9 deg and 2 m), and a correct
  /// localization, which restores them, would be refused for it.
  bool planar = false;
  /// Once localized, live features are matched guided by the VO-propagated prior (the taught
  /// landmarks projected into the live image) while the last attempt was taken. With
  /// guided_vo_m > 0 matching stays guided through failures and refusals until guided_vo_m of VO
  /// travel since the last localization taken; 0: unguided from the first failure on. Unguided
  /// matching competes every live keypoint with every taught one and finds a repeated structure (a
  /// fence post every 2.5 m) as readily as the right place, and its wrong answers agree with each
  /// other, so a reacquisition confirms them; the prior, a few metres of VO old, still knows
  /// which post is which. But a guided match lands near the prior that guides it: where most
  /// localizations are refused and a few are taken, a drifting prior is followed, and the check
  /// against it cannot tell.
  double guided_vo_m = 0.0;
  /// With guided_retry_vo_m = r > 0, a keyframe whose unguided match fails or is refused (and not
  /// confirmed as a reacquisition), up to r of VO travel since the last localization taken, is
  /// matched again guided by the prior, and the guided answer is taken when it passes the check
  /// against the prior; otherwise the unguided outcome stands (a refused one waits for its
  /// confirmation as before), unless guided_retry_reacquires. Unlike guided_vo_m, every keyframe
  /// after a failure is matched unguided first, so an unguided answer that agrees with the prior is
  /// still taken and a drifting prior keeps meeting independent ones; the guided answer only fills
  /// the gaps where unguided matching loses the place (a repeated structure, the night) or finds
  /// none.
  double guided_retry_vo_m = 0.0;
  /// With guided_retry_reacquires, a guided retry that succeeds but is refused, after an
  /// unguided match that found nothing, stands for the keyframe instead of that failure: it
  /// waits, and is confirmed as a reacquisition, as a refused guided match does within
  /// guided_vo_m. Where unguided matching finds nothing (the night) the guided answers can then
  /// confirm each other. Where it finds an answer, refused, that answer waits as before: an
  /// independent one, where guided answers near a drifting prior follow it (low sun ahead).
  bool guided_retry_reacquires = false;
  /// With correction_window_m = w > 0 the corrections taken over the last w metres of VO travel
  /// are checked together too: their sum with this one (the planar moves, as vectors) must be
  /// within max_correction_m plus each one's correction_per_vo_m x d. Each correction alone may
  /// be within the bound while many in a row walk the estimate away: localizations that keep
  /// answering the same place while the vehicle drives on (low sun ahead, 10 a second, 8 cm of
  /// travel apart) held a repeat's estimate back by 1.6 m in 2.5 s, 0.08 m a localization. Correct
  /// ones, each undoing the prior's error, sum to the change of the estimate's error and stay
  /// small. A reacquisition, and the first localization of a repeat, start a new window.
  double correction_window_m = 0.0;
  /// Share of a taken localization's change of heading that the estimate takes, in (0, 1]; the
  /// position is taken whole. 1: the localization's heading. A localization's heading is noisy
  /// (learned features at dusk and in fog: 1 to 4 deg, where its position is within 0.2 m), and
  /// the estimate keeps the last one taken through a stretch without localizations: with the
  /// heading from a gyro, which hardly drifts, for the whole stretch (1.6 deg held over 40 m:
  /// 1.1 m of lateral error). With a gain g < 1 the estimate's heading is an exponential moving
  /// average of the localizations', over about 1 / g of them, and a real heading error of the
  /// prior takes about as many to undo. Reacquisitions and the first localization of a repeat,
  /// which correct a prior taken to be wrong, are taken whole; with the check off
  /// (max_correction_m < 0) there are no reacquisitions, and every later localization is blended.
  double heading_gain = 1.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(max_correction_m));
    a->Visit(VTRB_NVP(correction_per_vo_m));
    a->Visit(VTRB_NVP(max_correction_deg));
    a->Visit(VTRB_NVP(correction_per_vo_deg));
    a->Visit(VTRB_NVP(reacquire_tolerance_m));
    a->Visit(VTRB_NVP(reacquire_distance_m));
    a->Visit(VTRB_NVP(reacquire_max_m));
    a->Visit(VTRB_NVP(reacquire_max_deg));
    a->Visit(VTRB_NVP(heading_gain));
    a->Visit(VTRB_NVP(planar));
    a->Visit(VTRB_NVP(reacquire_max_ignores_retries));
    a->Visit(VTRB_NVP(guided_retry_reacquires));
    a->Visit(VTRB_NVP(guided_vo_m));
    a->Visit(VTRB_NVP(guided_retry_vo_m));
    a->Visit(VTRB_NVP(correction_window_m));
  }

  /// Throws vtrb::FieldError naming the field out of its range.
  void Validate() const {
    CheckField(max_correction_m <= 10, "max_correction_m", "<= 10 m (< 0: off)");
    CheckField(correction_per_vo_m >= 0 && correction_per_vo_m <= 1, "correction_per_vo_m",
               "in [0, 1] m per m");
    CheckField(max_correction_deg > 0 && max_correction_deg <= 180, "max_correction_deg",
               "in (0, 180] deg");
    CheckField(correction_per_vo_deg >= 0 && correction_per_vo_deg <= 10, "correction_per_vo_deg",
               "in [0, 10] deg per m");
    CheckField(reacquire_tolerance_m >= 0 && reacquire_tolerance_m <= 1, "reacquire_tolerance_m",
               "in [0, 1] m");
    CheckField(reacquire_distance_m >= 0 && reacquire_distance_m <= 10, "reacquire_distance_m",
               "in [0, 10] m");
    CheckField(reacquire_max_m <= 100, "reacquire_max_m", "<= 100 m (< 0: off)");
    CheckField(reacquire_max_deg > 0 && reacquire_max_deg <= 180, "reacquire_max_deg",
               "in (0, 180] deg");
    CheckField(heading_gain > 0 && heading_gain <= 1, "heading_gain", "in (0, 1]");
    // Distances of VO travel.
    CheckField(guided_vo_m >= 0 && guided_vo_m <= 100, "guided_vo_m", "in [0, 100] m");
    CheckField(guided_retry_vo_m >= 0 && guided_retry_vo_m <= 100, "guided_retry_vo_m",
               "in [0, 100] m");
    CheckField(correction_window_m >= 0 && correction_window_m <= 100, "correction_window_m",
               "in [0, 100] m");
  }
  bool operator==(const PriorCheckConfig&) const = default;
};

}  // namespace vtrb::localization
