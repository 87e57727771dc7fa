#include "scenarios/scenario.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "localization/features/extractor_factory.h"
#include "robot/util/input_error.h"
#include "robot/util/mjcf_text.h"
#include "scenarios/yaml_fields.h"
#include "scenes/world.h"

namespace vtrb::scenarios {
namespace {

int MinutesOf(const std::string& hh_mm) {
  return std::stoi(hh_mm.substr(0, 2)) * 60 + std::stoi(hh_mm.substr(3, 2));
}

std::string HhMm(int minutes) {
  char text[16];
  std::snprintf(text, sizeof(text), "%02d:%02d", minutes / 60, minutes % 60);
  return text;
}

}  // namespace

Scenario LoadScenario(const std::filesystem::path& file) {
  return ParseScenario(yaml::LoadFile(file), file.string());
}

namespace {

/// The repeat times: a list of date-times, or a date with start, end and step (minutes).
void ReadRepeats(yaml::MapReader& root, Scenario& s) {
  // Repeats: a list of date-times, or a date with start, end and step.
  yaml::MapReader repeats = root.Child("repeats", true);
  if (repeats.Has("datetimes")) {
    std::vector<std::string> datetimes;
    repeats.Required("datetimes", datetimes);
    repeats.Check(!datetimes.empty(), "datetimes", "a non-empty list");
    for (const auto& d : datetimes) {
      CheckLocalDateTime(repeats, "datetimes", d);
      repeats.Check(std::count(datetimes.begin(), datetimes.end(), d) == 1, "datetimes",
                    "a list of different date-times ('" + d + "' is given twice)");
      const bool same_date = d.substr(0, 10) == s.teach_datetime.substr(0, 10);
      s.repeats.push_back({same_date ? d.substr(11, 5) : d, d});
    }
  } else {
    std::string date = s.teach_datetime.substr(0, 10);
    std::string from;
    std::string to;
    int step_min = 60;
    repeats.Optional("date", date);
    repeats.Required("from", from);
    repeats.Required("to", to);
    repeats.Optional("step_min", step_min);
    CheckLocalDateTime(repeats, "from", date + " " + from);
    CheckLocalDateTime(repeats, "to", date + " " + to);
    repeats.Check(step_min >= 1 && step_min <= 1440, "step_min", "in [1, 1440] minutes");
    repeats.Check(MinutesOf(to) >= MinutesOf(from), "to", "not before 'from'");
    for (int m = MinutesOf(from); m <= MinutesOf(to); m += step_min) {
      s.repeats.push_back({HhMm(m), date + " " + HhMm(m)});
    }
  }
  repeats.Finish();
}

/// The features of VO and of the map and localization, the model and its options.
void ReadFeatures(yaml::MapReader& root, Scenario& s) {
  // `features` sets both; `localization_features` overrides the map's and localization's.
  root.Optional("features", s.features);
  root.Check(localization::IsFeatureKind(s.features), "features", localization::kFeatureKinds);
  s.localization_features = s.features;
  root.Optional("localization_features", s.localization_features);
  root.Check(localization::IsFeatureKind(s.localization_features), "localization_features",
             localization::kFeatureKinds);
  ReadFeatureModel(root, {s.features, s.localization_features}, s.model);
  ReadLearnedOptions(root, s.learned);
  root.Optional("localization_max_features", s.localization_max_features);
  root.Check(localization::IsFeatureBudget(s.localization_max_features),
             "localization_max_features", "1 to 10000");
  root.Optional("keypoints_with_depth", s.keypoints_with_depth);
}

/// Wheel odometry, the gyro and how VO uses them; VO keyframes; localization's inliers.
void ReadOdometry(yaml::MapReader& root, Scenario& s) {
  root.Optional("wheel_odometry", s.wheel_odometry);
  root.Optional("gyro", s.gyro);
  root.Check(!s.gyro || s.wheel_odometry, "gyro", "false, or true with wheel_odometry: true");
  root.Optional("vo_wheel_check", s.vo_wheel_check);
  root.Check(!s.vo_wheel_check || s.wheel_odometry, "vo_wheel_check",
             "false, or true with wheel_odometry: true");
  root.Optional("vo_wheel_scale", s.vo_wheel_scale);
  root.Check(!s.vo_wheel_scale || s.wheel_odometry, "vo_wheel_scale",
             "false, or true with wheel_odometry: true");
  root.Optional("vo_gyro_yaw", s.vo_gyro_yaw);
  root.Check(!s.vo_gyro_yaw || s.gyro, "vo_gyro_yaw", "false, or true with gyro: true");
  root.Optional("vo_thinning_keyframe_m", s.vo_thinning_keyframe_m);
  root.Check(s.vo_thinning_keyframe_m >= 0.0 && s.vo_thinning_keyframe_m <= 10.0,
             "vo_thinning_keyframe_m", "in [0, 10] metres");
  root.Optional("localization_min_inliers", s.localization_min_inliers);
  root.Check(s.localization_min_inliers >= 3 && s.localization_min_inliers <= 1000,
             "localization_min_inliers", "3 to 1000");
}

/// The path tracker: its type, speed, gains and limits.
void ReadController(yaml::MapReader& root, Scenario& s) {
  yaml::MapReader control = root.Child("controller");
  control.Optional("type", s.controller.type);
  control.Check(s.controller.type == "mpc" || s.controller.type == "geometric", "type",
                "mpc or geometric");
  double max_speed = s.controller.mpc.speed.max_speed_mps;
  control.Optional("max_speed_mps", max_speed);
  control.Check(max_speed > 0.05 && max_speed <= 3, "max_speed_mps", "in (0.05, 3] m/s");
  s.controller.mpc.speed.max_speed_mps = max_speed;
  s.controller.geometric.speed_mps = max_speed;
  control.Optional("lateral_gain", s.controller.geometric.lateral_gain);
  control.Optional("heading_gain", s.controller.geometric.heading_gain);
  control.Optional("max_yaw_rate_radps", s.controller.geometric.max_yaw_rate_radps);
  control.Optional("lateral_weight", s.controller.mpc.lateral_weight);
  control.Optional("heading_weight", s.controller.mpc.heading_weight);
  control.Optional("horizon_steps", s.controller.mpc.horizon_steps);
  control.Optional("step_s", s.controller.mpc.step_s);
  control.Optional("max_angular_radps", s.controller.mpc.max_angular_radps);
  control.Optional("max_linear_accel_mps2", s.controller.mpc.max_linear_accel_mps2);
  control.Optional("max_angular_accel_radps2", s.controller.mpc.max_angular_accel_radps2);
  control.Finish();
  try {
    s.controller.Validate();
  } catch (const InputError& e) {
    root.Fail("controller", std::string("is not valid: ") + e.what());
  }
}

/// The seeds, the lighting (headlights, fog) and the camera.
void ReadSeedsLightingAndCamera(yaml::MapReader& root, Scenario& s) {
  yaml::MapReader seeds = root.Child("seeds");
  seeds.Optional("teach", s.teach_seed);
  seeds.Optional("repeats", s.repeat_seed);
  seeds.Finish();
  yaml::MapReader lighting = root.Child("lighting");
  lighting.Optional("headlights", s.headlights);
  lighting.Check(s.headlights == "auto" || s.headlights == "on" || s.headlights == "off",
                 "headlights", "auto, on or off");
  double fog = -1.0;
  if (lighting.Optional("fog_density_per_m", fog)) {
    lighting.Check(fog >= 0 && fog <= 1, "fog_density_per_m", "in [0, 1] per metre");
    s.fog_density_per_m = fog;
  }
  lighting.Finish();
  yaml::MapReader camera = root.Child("camera");
  ReadRenderer(camera, "renderer", s.renderer);
  camera.Optional("effects", s.camera_effects);
  camera.Optional("noise_seed", s.noise_seed);
  camera.Finish();
}

}  // namespace

Scenario ParseScenario(const YAML::Node& document, const std::string& file) {
  yaml::MapReader root(document, file, "");
  Scenario s;
  root.Required("name", s.name);
  root.Required("world", s.world);
  try {
    scenes::ResolveWorldFile(s.world);
  } catch (const InputError& e) {
    root.Check(false, "world", std::string("a shipped world or a world file (") + e.what() + ")");
  }

  // Place and times.
  config::ReadChild(root, "place", s.place);
  root.Required("teach", s.teach_datetime);
  CheckLocalDateTime(root, "teach", s.teach_datetime);

  ReadRepeats(root, s);

  // Route part, features, odometry, controller, speeds and limits.
  config::ReadChild(root, "route", s.route);
  ReadFeatures(root, s);
  ReadOdometry(root, s);
  ReadController(root, s);
  root.Optional("teach_speed_mps", s.teach_speed_mps);
  root.Check(s.teach_speed_mps > 0.05 && s.teach_speed_mps <= 3, "teach_speed_mps",
             "in (0.05, 3] m/s");
  root.Optional("corridor_m", s.corridor_m);
  root.Check(s.corridor_m > 0.1 && s.corridor_m <= 10, "corridor_m", "in (0.1, 10] m");
  root.Optional("camera_rate_hz", s.camera_rate_hz);
  root.Check(s.camera_rate_hz >= 1 && s.camera_rate_hz <= 50, "camera_rate_hz", "in [1, 50] Hz");
  root.Optional("start_offset_m", s.start_offset_m);
  root.Check(s.start_offset_m >= 0 && s.start_offset_m <= 1, "start_offset_m", "in [0, 1] m");
  ReadSeedsLightingAndCamera(root, s);
  yaml::MapReader check = root.Child("prior_check");
  config::Read(check, s.prior_check);
  root.Optional("images_per_repeat", s.images_per_repeat);
  root.Check(s.images_per_repeat >= 0 && s.images_per_repeat <= 100, "images_per_repeat",
             "in [0, 100]");
  yaml::MapReader expectations = root.Child("expectations");
  s.expectations = ReadExpectations(expectations);
  root.Finish();
  return s;
}

std::string ScenarioYaml(const Scenario& s) {
  std::ostringstream out;
  out << "name: " << s.name << "\nworld: " << s.world
      << "\nplace: {latitude_deg: " << MjcfNumber(s.place.latitude_deg)
      << ", longitude_deg: " << MjcfNumber(s.place.longitude_deg)
      << ", utc_offset_h: " << MjcfNumber(s.place.utc_offset_h) << "}\nteach: \""
      << s.teach_datetime << "\"\nrepeats:\n  datetimes:\n";
  for (const auto& r : s.repeats) out << "    - \"" << r.datetime << "\"\n";
  out << "route: {from_m: " << MjcfNumber(s.route.from_m)
      << ", length_m: " << MjcfNumber(s.route.length_m) << "}\nfeatures: " << s.features
      << "\nlocalization_features: " << s.localization_features
      << "\nlearned_input_divisor: " << s.learned.input_divisor
      << "\nlearned_keypoint_window: " << s.learned.keypoint_window;
  // Written only when set, so that the files (and teach keys) of the scenarios before it stay as
  // they were; so is vo_gyro_yaw below.
  if (!s.model.empty()) out << "\nmodel: " << nlohmann::json(s.model).dump();
  if (s.learned.white_balance) out << "\nlearned_white_balance: true";
  if (s.localization_max_features != Scenario{}.localization_max_features) {
    out << "\nlocalization_max_features: " << s.localization_max_features;
  }
  out << "\nkeypoints_with_depth: " << (s.keypoints_with_depth ? "true" : "false")
      << "\nwheel_odometry: " << (s.wheel_odometry ? "true" : "false")
      << "\ngyro: " << (s.gyro ? "true" : "false")
      << "\nvo_wheel_check: " << (s.vo_wheel_check ? "true" : "false")
      << "\nvo_wheel_scale: " << (s.vo_wheel_scale ? "true" : "false");
  if (s.vo_gyro_yaw) out << "\nvo_gyro_yaw: true";
  out << "\nvo_thinning_keyframe_m: " << MjcfNumber(s.vo_thinning_keyframe_m)
      << "\nlocalization_min_inliers: " << s.localization_min_inliers
      << "\ncontroller: {type: " << s.controller.type
      << ", max_speed_mps: " << MjcfNumber(s.controller.mpc.speed.max_speed_mps)
      << ", lateral_gain: " << MjcfNumber(s.controller.geometric.lateral_gain)
      << ", heading_gain: " << MjcfNumber(s.controller.geometric.heading_gain)
      << ", lateral_weight: " << MjcfNumber(s.controller.mpc.lateral_weight)
      << ", heading_weight: " << MjcfNumber(s.controller.mpc.heading_weight)
      << ", max_yaw_rate_radps: " << MjcfNumber(s.controller.geometric.max_yaw_rate_radps)
      << ", horizon_steps: " << s.controller.mpc.horizon_steps
      << ", step_s: " << MjcfNumber(s.controller.mpc.step_s)
      << ", max_angular_radps: " << MjcfNumber(s.controller.mpc.max_angular_radps)
      << ", max_linear_accel_mps2: " << MjcfNumber(s.controller.mpc.max_linear_accel_mps2)
      << ", max_angular_accel_radps2: " << MjcfNumber(s.controller.mpc.max_angular_accel_radps2)
      << "}\nteach_speed_mps: " << MjcfNumber(s.teach_speed_mps)
      << "\ncorridor_m: " << MjcfNumber(s.corridor_m)
      << "\ncamera_rate_hz: " << MjcfNumber(s.camera_rate_hz)
      << "\nstart_offset_m: " << MjcfNumber(s.start_offset_m) << "\nseeds: {teach: " << s.teach_seed
      << ", repeats: " << s.repeat_seed << "}\nimages_per_repeat: " << s.images_per_repeat
      << "\nlighting: {headlights: " << s.headlights;
  if (s.fog_density_per_m) out << ", fog_density_per_m: " << MjcfNumber(*s.fog_density_per_m);
  out << "}\ncamera: {renderer: " << sim::RendererName(s.renderer)
      << ", effects: " << (s.camera_effects ? "true" : "false") << ", noise_seed: " << s.noise_seed
      << "}\nprior_check: {max_correction_m: " << MjcfNumber(s.prior_check.max_correction_m)
      << ", correction_per_vo_m: " << MjcfNumber(s.prior_check.correction_per_vo_m)
      << ", max_correction_deg: " << MjcfNumber(s.prior_check.max_correction_deg)
      << ", correction_per_vo_deg: " << MjcfNumber(s.prior_check.correction_per_vo_deg)
      << ", reacquire_tolerance_m: " << MjcfNumber(s.prior_check.reacquire_tolerance_m)
      << ", reacquire_distance_m: " << MjcfNumber(s.prior_check.reacquire_distance_m)
      << ", reacquire_max_m: " << MjcfNumber(s.prior_check.reacquire_max_m)
      << ", reacquire_max_deg: " << MjcfNumber(s.prior_check.reacquire_max_deg)
      << ", reacquire_max_ignores_retries: "
      << (s.prior_check.reacquire_max_ignores_retries ? "true" : "false")
      << ", planar: " << (s.prior_check.planar ? "true" : "false")
      << ", guided_vo_m: " << MjcfNumber(s.prior_check.guided_vo_m)
      << ", guided_retry_vo_m: " << MjcfNumber(s.prior_check.guided_retry_vo_m)
      << ", guided_retry_reacquires: " << (s.prior_check.guided_retry_reacquires ? "true" : "false")
      << ", correction_window_m: " << MjcfNumber(s.prior_check.correction_window_m)
      << ", heading_gain: " << MjcfNumber(s.prior_check.heading_gain) << "}\n";
  // Written only when set: a scenario without expectations keeps the file it had before them.
  const std::string expectations = ExpectationsYaml(s.expectations, 2);
  if (!expectations.empty()) out << "expectations:\n" << expectations;
  return out.str();
}

}  // namespace vtrb::scenarios
