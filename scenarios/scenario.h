#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "controller/tracker_factory.h"
#include "localization/features/learned_options.h"
#include "localization/navigator/localizer_settings.h"
#include "localization/navigator/prior_check.h"
#include "robot/util/name_value.h"
#include "scenarios/expectations.h"
#include "scenes/route.h"
#include "sim/renderer_kind.h"
#include "sim/sun.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace vtrb::scenarios {

/// One repeat of a scenario: when it is driven.
struct RepeatSpec {
  std::string label;     ///< "HH:MM" (or "YYYY-MM-DD HH:MM" when dates differ)
  std::string datetime;  ///< local "YYYY-MM-DD HH:MM"
};

/// The seeds of a scenario's draws (`seeds:`).
struct SeedsConfig {
  std::uint64_t teach = 1;    ///< the teach driver's variation
  std::uint64_t repeats = 2;  ///< repeat start offsets

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(teach));
    a->Visit(VTRB_NVP(repeats));
  }
  bool operator==(const SeedsConfig&) const = default;
};

/// The light besides the sun, which place and time give (`lighting:`).
struct LightingConfig {
  std::string headlights = "auto";          ///< auto (below -6 deg sun elevation), on or off
  std::optional<double> fog_density_per_m;  ///< fixed fog, per metre; absent: the pre-dawn fog rule

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(headlights));
    a->Visit(VTRB_NVP(fog_density_per_m));
  }
  /// Throws vtrb::FieldError naming the field when a value is out of range.
  void Validate() const;
  bool operator==(const LightingConfig&) const = default;
};

/// The simulated stereo camera (`camera:`).
struct CameraConfig {
  /// Which renderer makes the camera's light: the HDR renderer and radiometric camera, or
  /// MuJoCo's renderer (for comparison).
  sim::RendererKind renderer = sim::kDefaultRenderer;
  bool effects = true;           ///< flare and sensor noise (and MuJoCo's exposure)
  std::uint64_t noise_seed = 3;  ///< camera noise (each repeat adds its index)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(renderer));
    a->Visit(VTRB_NVP(effects));
    a->Visit(VTRB_NVP(noise_seed));
  }
  bool operator==(const CameraConfig&) const = default;
};

/// A closed-loop teach-and-repeat scenario, as read from YAML (scenarios/*.yaml): the components'
/// Configs and the scenario's own fields, each read, written and checked through Serialize and
/// Validate (config/yaml_archive.h). Two fields have YAML forms of their own, read and written
/// by LoadScenario and ScenarioYaml: the repeat times and the expectations.
struct Scenario {
  std::string name;
  std::string world = "proving_ground";             ///< shipped world name or world YAML file
  sim::GeoLocation place{43.7822, -79.4661, -4.0};  ///< where the sun is computed
  std::string teach_datetime = "2021-08-03 12:00";  ///< key `teach`, local "YYYY-MM-DD HH:MM"
  std::vector<RepeatSpec> repeats;
  scenes::RoutePartConfig route;  ///< the part of the world's route to teach
  std::string features = "orb";   ///< for VO: sift or orb
  /// For the map and localization: sift or orb (when a file does not give it: `features`).
  std::string localization_features = "orb";
  /// The feature model file (FeatureExtractorConfig::model): for learned features a vtrbench
  /// model or the paper's published weights (empty: the shipped model), for torchscript features
  /// the module (required). Relative to the scenario file; made absolute when read.
  std::string model;
  /// The learned network's options (keys learned_input_divisor, learned_keypoint_window and
  /// learned_white_balance).
  localization::LearnedOptions learned;
  /// The map's and localization's keypoint budget, 1 to 10000 (FeatureExtractorConfig::
  /// max_features); VO keeps 1000. With the learned extractor's 2x2 windows a budget of 4000 gives
  /// more inliers at night and at low sun (README, "Learned features"), at ~0.2 s of matching per
  /// vertex matched.
  int localization_max_features = 1000;
  /// Keypoints only where stereo gives a depth (StereoMatcher::DepthMask): every kind's
  /// keypoint budget is spent on keypoints that get a landmark.
  bool keypoints_with_depth = false;
  /// VO predicts with wheel odometry (robot::WheelOdometry), not at constant velocity, on the
  /// frames it cannot track.
  bool wheel_odometry = false;
  /// The wheel odometry's heading follows a yaw-rate gyro (robot::Gyro, its default noise, seeded
  /// from camera.noise_seed) instead of the wheels' difference; only with wheel_odometry.
  bool gyro = false;
  /// VO takes a tracked frame whose motion differs from the wheels' by more than 5 cm or 1.5 deg
  /// as not tracked (VisualOdometry::Config::odometry_check_m, _deg); only with wheel_odometry.
  bool vo_wheel_check = false;
  /// VO scales a tracked frame's travel from its keyframe to the wheels' (VisualOdometry::Config::
  /// odometry_scale): the rotation and direction from VO, the distance from the wheels; only with
  /// wheel_odometry.
  bool vo_wheel_scale = false;
  /// VO takes a tracked frame's heading from its keyframe from the gyro (VisualOdometry::Config::
  /// odometry_yaw): the tilt and direction of travel from VO; only with gyro.
  bool vo_gyro_yaw = false;
  /// VO makes a keyframe because tracking thins out only this far from the last one, metres
  /// (VisualOdometry::Config::thinning_keyframe_m); 0: at once, as by default.
  double vo_thinning_keyframe_m = 0.0;
  /// The localizer's settings (keys matcher_ratio, matcher_mutual, joint_window, refine_matches,
  /// rematch_radius_px and localization_min_inliers, as a comparison's). The learned features'
  /// many mutual matches let RANSAC find chance consensus sets of tens of matches in dense fog
  /// (README, "Learned features"), so their sweeps ask for more inliers than the default 6.
  localization::LocalizerSettings localizer;
  controller::TrackerConfig controller;
  double teach_speed_mps = 0.8;
  double corridor_m = 1.5;       ///< a repeat leaving this lateral error is not autonomous
  double camera_rate_hz = 10.0;  ///< also the navigation and control rate
  double start_offset_m = 0.1;   ///< largest lateral offset of a repeat's start (seeded)
  SeedsConfig seeds;
  int images_per_repeat = 3;  ///< left camera images saved per repeat
  LightingConfig lighting;
  CameraConfig camera;
  /// The navigator's check of localizations against the VO-propagated prior.
  localization::PriorCheckConfig prior_check;
  /// Bounds checked after the run (`vtrbench run` exits 3 when one fails) and the tolerances of
  /// `vtrbench diff`; none by default.
  Expectations expectations;

  /// The fields in the order of the scenario files, besides repeats and expectations.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(name));
    a->Visit(VTRB_NVP(world));
    a->Visit(VTRB_NVP(place));
    a->Visit(MakeNameValue("teach", &teach_datetime));
    a->Visit(VTRB_NVP(route));
    a->Visit(VTRB_NVP(features));
    a->Visit(VTRB_NVP(localization_features));
    a->Visit(VTRB_NVP(model));
    learned.Serialize(a);  // its keys sit at the top level
    a->Visit(VTRB_NVP(localization_max_features));
    a->Visit(VTRB_NVP(keypoints_with_depth));
    a->Visit(VTRB_NVP(wheel_odometry));
    a->Visit(VTRB_NVP(gyro));
    a->Visit(VTRB_NVP(vo_wheel_check));
    a->Visit(VTRB_NVP(vo_wheel_scale));
    a->Visit(VTRB_NVP(vo_gyro_yaw));
    a->Visit(VTRB_NVP(vo_thinning_keyframe_m));
    localizer.Serialize(a);  // its keys sit at the top level
    a->Visit(VTRB_NVP(controller));
    a->Visit(VTRB_NVP(teach_speed_mps));
    a->Visit(VTRB_NVP(corridor_m));
    a->Visit(VTRB_NVP(camera_rate_hz));
    a->Visit(VTRB_NVP(start_offset_m));
    a->Visit(VTRB_NVP(seeds));
    a->Visit(VTRB_NVP(images_per_repeat));
    a->Visit(VTRB_NVP(lighting));
    a->Visit(VTRB_NVP(camera));
    a->Visit(VTRB_NVP(prior_check));
  }
  /// Checks the ranges and the fields that depend on one another, and the components' Configs;
  /// throws vtrb::FieldError naming the field ("controller.horizon_steps" for a component's).
  void Validate() const;
};

/// Reads a scenario. Unknown keys, wrong types and out-of-range values throw vtrb::InputError with
/// file:line:col and the field.
Scenario LoadScenario(const std::filesystem::path& file);

/// Reads a scenario from a YAML document that came from `file` (named in error messages).
Scenario ParseScenario(const YAML::Node& document, const std::string& file);

/// The scenario as YAML, every field with its effective value (written into the output folder).
std::string ScenarioYaml(const Scenario& scenario);

}  // namespace vtrb::scenarios
