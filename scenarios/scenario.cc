#include "scenarios/scenario.h"

#include <algorithm>
#include <utility>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "localization/features/extractor_factory.h"
#include "robot/util/input_error.h"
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

/// FieldError naming `field` unless `needed` is set too.
void CheckNeeds(bool flag, bool needed, const char* field, const char* needed_key) {
  if (flag && !needed) {
    throw FieldError(field, std::string("false, or true with ") + needed_key + ": true");
  }
}

}  // namespace

void LightingConfig::Validate() const {
  CheckField(headlights == "auto" || headlights == "on" || headlights == "off", "headlights",
             "auto, on or off");
  CheckField(!fog_density_per_m || (*fog_density_per_m >= 0 && *fog_density_per_m <= 1),
             "fog_density_per_m", "in [0, 1] per metre");
}

void Scenario::Validate() const {
  CheckLocalDateTimeField(teach_datetime, "teach");
  ValidateNested(place, "place");
  ValidateNested(route, "route");
  CheckField(localization::IsFeatureKind(features), "features", localization::kFeatureKinds);
  CheckField(localization::IsFeatureKind(localization_features), "localization_features",
             localization::kFeatureKinds);
  learned.Validate();
  CheckField(localization::IsFeatureBudget(localization_max_features), "localization_max_features",
             "1 to 10000");
  // Wheel odometry, the gyro and how VO uses them.
  CheckNeeds(gyro, wheel_odometry, "gyro", "wheel_odometry");
  CheckNeeds(vo_wheel_check, wheel_odometry, "vo_wheel_check", "wheel_odometry");
  CheckNeeds(vo_wheel_scale, wheel_odometry, "vo_wheel_scale", "wheel_odometry");
  CheckNeeds(vo_gyro_yaw, gyro, "vo_gyro_yaw", "gyro");
  CheckField(vo_thinning_keyframe_m >= 0.0 && vo_thinning_keyframe_m <= 10.0,
             "vo_thinning_keyframe_m", "in [0, 10] metres");
  localizer.Validate();
  ValidateNested(controller, "controller");
  CheckField(teach_speed_mps > 0.05 && teach_speed_mps <= 3, "teach_speed_mps", "in (0.05, 3] m/s");
  CheckField(corridor_m > 0.1 && corridor_m <= 10, "corridor_m", "in (0.1, 10] m");
  CheckField(camera_rate_hz >= 1 && camera_rate_hz <= 50, "camera_rate_hz", "in [1, 50] Hz");
  CheckField(start_offset_m >= 0 && start_offset_m <= 1, "start_offset_m", "in [0, 1] m");
  CheckField(images_per_repeat >= 0 && images_per_repeat <= 100, "images_per_repeat",
             "in [0, 100]");
  ValidateNested(lighting, "lighting");
  ValidateNested(prior_check, "prior_check");
}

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
  root.Required("teach", s.teach_datetime);
  CheckLocalDateTime(root, "teach", s.teach_datetime);
  // `features` sets both kinds; `localization_features` overrides the map's and localization's.
  root.Optional("features", s.features);
  s.localization_features = s.features;
  // The two fields with forms of their own, then the rest through Serialize and Validate.
  ReadRepeats(root, s);
  yaml::MapReader expectations = root.Child("expectations");
  s.expectations = ReadExpectations(expectations);
  config::Read(root, s);
  ReadFeatureModel(root, {s.features, s.localization_features}, s.model);
  return s;
}

std::string ScenarioYaml(const Scenario& s) {
  std::string out = config::Write(s);
  out += "repeats:\n  datetimes:\n";
  for (const auto& r : s.repeats) {
    out += "    - " + config::YamlWriteArchive::Quoted(r.datetime) + "\n";
  }
  // Written only when set: a scenario without expectations has no such section.
  const std::string expectations = ExpectationsYaml(s.expectations, 2);
  if (!expectations.empty()) out += "expectations:\n" + expectations;
  return out;
}

}  // namespace vtrb::scenarios
