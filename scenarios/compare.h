#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "localization/features/learned_options.h"
#include "localization/navigator/localizer_settings.h"
#include "robot/util/name_value.h"
#include "scenes/route.h"
#include "sim/renderer_kind.h"
#include "sim/sun.h"

namespace vtrb::scenarios {

/// An offline feature comparison (the paper's Table I in simulation), as read from YAML through
/// its Serialize visitor (config/yaml_archive.h).
struct Comparison {
  std::string name;
  std::string world = "campus";
  sim::GeoLocation place{43.7822, -79.4661, -4.0};
  std::string date = "2021-08-03";
  std::vector<std::string> teach = {"12:00"};   ///< teach conditions, local "HH:MM"
  std::vector<std::string> repeat = {"12:00"};  ///< repeat conditions, local "HH:MM"
  std::vector<std::string> features = {"sift", "orb"};
  scenes::RoutePartConfig route;    ///< the part of the world's route driven
  double keyframe_spacing_m = 0.3;  ///< a keyframe every this much of driving
  double speed_mps = 0.8;
  /// The localizers' settings (the same keys as a scenario's).
  localization::LocalizerSettings localizer;
  /// The feature model file of the learned and torchscript kinds (FeatureExtractorConfig::model;
  /// empty: the shipped learned model).
  std::string model;
  /// The learned network's options (keys learned_input_divisor, learned_keypoint_window and
  /// learned_white_balance).
  localization::LearnedOptions learned;
  /// Keypoints only where stereo gives a depth (StereoMatcher::DepthMask): every kind's
  /// keypoint budget is spent on keypoints that get a landmark.
  bool keypoints_with_depth = false;
  sim::RendererKind renderer = sim::kDefaultRenderer;  ///< which renderer makes the images
  int max_features = 1000;  ///< every kind's keypoint budget (ExtractorConfig::max_features)
  std::uint64_t seed = 1;   ///< driver variation; each drive adds its index

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(name));
    a->Visit(VTRB_NVP(world));
    a->Visit(VTRB_NVP(place));
    a->Visit(VTRB_NVP(date));
    a->Visit(VTRB_NVP(teach));
    a->Visit(VTRB_NVP(repeat));
    a->Visit(VTRB_NVP(features));
    a->Visit(VTRB_NVP(model));
    a->Visit(VTRB_NVP(route));
    a->Visit(VTRB_NVP(keyframe_spacing_m));
    a->Visit(VTRB_NVP(speed_mps));
    localizer.Serialize(a);  // its keys and the learned options' sit at the top level
    learned.Serialize(a);
    a->Visit(VTRB_NVP(keypoints_with_depth));
    a->Visit(VTRB_NVP(renderer));
    a->Visit(VTRB_NVP(max_features));
    a->Visit(VTRB_NVP(seed));
  }
  /// Checks the ranges, the times and the feature kinds; throws vtrb::FieldError naming the field.
  void Validate() const;
  bool operator==(const Comparison&) const = default;
};

/// Reads a comparison file. Bad input throws vtrb::InputError with file:line:col and the field.
Comparison LoadComparison(const std::filesystem::path& file);

/// Drives the route on ground truth once per condition (the scripted driver, its variation seeded
/// per drive), keeping stereo features of keyframes every keyframe_spacing_m; builds a map from
/// each teach drive (vertices at the ground-truth keyframe poses) and localizes every keyframe of
/// every repeat drive against it, unguided, from its ground-truth prior. Writes `out/compare.json`
/// (DESIGN.md: per feature type the teach and repeat labels, median inliers and the share of repeat
/// keyframes with at least 6 inliers, [teach][repeat]) and returns it.
nlohmann::json RunComparison(const Comparison& comparison, const std::filesystem::path& out,
                             const std::function<void(double, const std::string&)>& progress);

}  // namespace vtrb::scenarios
