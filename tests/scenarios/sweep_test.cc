#include "scenarios/sweep.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "robot/util/input_error.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"
#include "tests/fresh_dir.h"

namespace vtrb::scenarios {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBase = R"(name: base
world: proving_ground
teach: "2021-08-03 12:00"
repeats:
  datetimes: ["2021-08-03 12:00", "2021-08-03 16:00"]
route: {from_m: 0, length_m: 4}
controller: {type: mpc, max_speed_mps: 0.8}
images_per_repeat: 1
)";

/// A fresh directory with the base scenario and a sweep file of the given text.
fs::path WriteSweep(const std::string& name, const std::string& sweep) {
  const fs::path dir = vtrb::testing::FreshDir("sweep_" + name);
  std::ofstream(dir / "base.yaml") << kBase;
  std::ofstream(dir / "sweep.yaml") << sweep;
  return dir / "sweep.yaml";
}

std::string ErrorOf(const fs::path& file) {
  try {
    LoadSweep(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, GridExpandsToItsProductInFileOrder) {
  const Sweep sweep = LoadSweep(WriteSweep("grid", R"(name: grid
scenario: base.yaml
grid:
  controller.max_speed_mps: [0.5, 0.8]
  seeds.repeats: [1, 2, 3]
)"));
  ASSERT_EQ(sweep.runs.size(), 6u);
  EXPECT_EQ(sweep.grid_keys,
            (std::vector<std::string>{"controller.max_speed_mps", "seeds.repeats"}));
  EXPECT_DOUBLE_EQ(sweep.runs[0].params.at("controller.max_speed_mps").get<double>(), 0.5);
  EXPECT_EQ(sweep.runs[0].params.at("seeds.repeats").get<int>(), 1);
  EXPECT_EQ(sweep.runs[2].params.at("seeds.repeats").get<int>(), 3);
  EXPECT_DOUBLE_EQ(sweep.runs[5].params.at("controller.max_speed_mps").get<double>(), 0.8);
  std::set<std::string> ids;
  for (const SweepRun& run : sweep.runs) ids.insert(run.id);
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(sweep.runs[0].id.rfind("max_speed_mps-0.5_repeats-1-", 0), 0u) << sweep.runs[0].id;
}

TEST(Sweep, GeneratedScenariosCarryTheGridValues) {
  const fs::path file = WriteSweep("values", R"(name: values
scenario: base.yaml
grid:
  controller.max_speed_mps: [0.5]
  controller.lateral_weight: [20]
  features: [sift]
  world: [campus]
)");
  const Sweep sweep = LoadSweep(file);
  ASSERT_EQ(sweep.runs.size(), 1u);
  const fs::path yaml = file.parent_path() / "run.yaml";
  std::ofstream(yaml) << sweep.runs[0].scenario_yaml;
  const Scenario s = LoadScenario(yaml);
  EXPECT_DOUBLE_EQ(s.controller.max_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.mpc.lateral_weight, 20.0);
  EXPECT_EQ(s.features, "sift");
  EXPECT_EQ(s.world, "campus");
  EXPECT_EQ(s.repeats.size(), 2u);
  EXPECT_EQ(s.name, "values_max_speed_mps-0.5_lateral_weight-20_features-sift_world-campus");
}

TEST(Sweep, IdsAreStableAcrossLoadsAndGridEdits) {
  const std::string text = "name: stable\nscenario: base.yaml\ngrid:\n  seeds.repeats: [1, 2]\n";
  const Sweep first = LoadSweep(WriteSweep("stable", text));
  const Sweep again = LoadSweep(WriteSweep("stable", text));
  ASSERT_EQ(first.runs.size(), again.runs.size());
  for (std::size_t i = 0; i < first.runs.size(); ++i) EXPECT_EQ(first.runs[i].id, again.runs[i].id);
  // Adding a value keeps the ids of the points that were there (an id names its scenario).
  const Sweep grown = LoadSweep(WriteSweep(
      "stable", "name: stable\nscenario: base.yaml\ngrid:\n  seeds.repeats: [0, 1, 2]\n"));
  ASSERT_EQ(grown.runs.size(), 3u);
  EXPECT_EQ(grown.runs[1].id, first.runs[0].id);
  EXPECT_EQ(grown.runs[2].id, first.runs[1].id);
  // Another base gives other ids.
  const Sweep other =
      LoadSweep(WriteSweep("stable_other",
                           "name: stable\nscenario: base.yaml\nrepeats: {datetimes: [\"2021-08-03 "
                           "09:00\"]}\ngrid:\n  seeds.repeats: [1, 2]\n"));
  EXPECT_NE(other.runs[0].id, first.runs[0].id);
}

TEST(Sweep, SplitRepeatsMakesOneRunPerRepeatTime) {
  const Sweep sweep = LoadSweep(WriteSweep("split", R"(name: split
scenario: base.yaml
repeats: {from: "03:00", to: "05:00", step_min: 60}
split_repeats: true
grid:
  features: [sift, orb]
)"));
  ASSERT_EQ(sweep.runs.size(), 6u);
  EXPECT_EQ(sweep.runs[0].params.at("repeat"), "2021-08-03 03:00");
  EXPECT_EQ(sweep.runs[2].params.at("repeat"), "2021-08-03 05:00");
  EXPECT_EQ(sweep.runs[3].params.at("features"), "orb");
  EXPECT_NE(sweep.runs[0].scenario_yaml.find("2021-08-03 03:00"), std::string::npos);
  EXPECT_EQ(sweep.runs[0].scenario_yaml.find("2021-08-03 04:00"), std::string::npos);
}

TEST(Sweep, RunsShareATeachExactlyWhenOnlyRepeatFieldsDiffer) {
  // Split repeat times, controller gains, prior checks and repeat seeds leave the teach alone.
  const Sweep shared = LoadSweep(WriteSweep("teach_shared", R"(name: shared
scenario: base.yaml
split_repeats: true
grid:
  controller.max_speed_mps: [0.5, 0.8]
  prior_check.max_correction_m: [0.15, 0.5]
  seeds.repeats: [1, 2]
  localization_min_inliers: [6, 25]
)"));
  ASSERT_EQ(shared.runs.size(), 32u);
  EXPECT_TRUE(shared.share_teach);
  std::set<std::string> ids;
  for (const SweepRun& run : shared.runs) ids.insert(run.teach_id);
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_EQ(shared.runs[0].teach_id.rfind("teach-", 0), 0u);
  EXPECT_EQ(shared.runs[0].teach_id.size(), 14u);

  // The teach time, features, sensors, seeds and route each make another teach.
  const Sweep apart = LoadSweep(WriteSweep("teach_apart", R"(name: apart
scenario: base.yaml
share_teach: false
grid:
  teach: ["2021-08-03 12:00", "2021-08-03 16:00"]
  features: [orb, sift]
  wheel_odometry: [false, true]
  seeds.teach: [1, 2]
  route.length_m: [4, 5]
)"));
  ASSERT_EQ(apart.runs.size(), 32u);
  EXPECT_FALSE(apart.share_teach);
  ids.clear();
  for (const SweepRun& run : apart.runs) ids.insert(run.teach_id);
  EXPECT_EQ(ids.size(), 32u);
}

TEST(Sweep, TeachSettingsFollowTheWorldFileAndTheLearnedModel) {
  const fs::path dir = WriteSweep("teach_world", "name: w\nscenario: base.yaml\n").parent_path();
  Scenario scenario;
  scenario.world = (dir / "world.yaml").string();
  std::ofstream(scenario.world) << "name: a\n";
  const std::string a = TeachSettingsYaml(scenario);
  std::ofstream(scenario.world) << "name: b\n";
  EXPECT_NE(TeachSettingsYaml(scenario), a);
  std::ofstream(scenario.world) << "name: a\n";
  EXPECT_EQ(TeachSettingsYaml(scenario), a);

  // The learned model's bytes count when either feature kind is learned.
  const fs::path model = dir / "model.pt";
  ::setenv("VTRB_LEARNED_MODEL", model.c_str(), 1);
  std::ofstream(model) << "one";
  EXPECT_EQ(TeachSettingsYaml(scenario), a);  // orb: no model
  scenario.localization_features = "learned";
  const std::string one = TeachSettingsYaml(scenario);
  std::ofstream(model) << "two";
  EXPECT_NE(TeachSettingsYaml(scenario), one);
  ::unsetenv("VTRB_LEARNED_MODEL");
}

TEST(Sweep, TeachSettingsHoldThePriorCheckAtItsDefaults) {
  const fs::path dir = WriteSweep("teach_check", "name: c\nscenario: base.yaml\n").parent_path();
  Scenario scenario;
  scenario.world = (dir / "world.yaml").string();
  std::ofstream(scenario.world) << "name: a\n";
  const std::string settings = TeachSettingsYaml(scenario);
  EXPECT_NE(settings.find("\nprior_check:\n  max_correction_m: 0.3\n"), std::string::npos)
      << settings;
  EXPECT_NE(settings.find("\nlocalization_features: "), std::string::npos) << settings;
  scenario.prior_check.max_correction_m = 0.15;
  scenario.prior_check.guided_retry_vo_m = 10.0;
  EXPECT_EQ(TeachSettingsYaml(scenario), settings);
  EXPECT_NE(ScenarioYaml(scenario).find("guided_retry_vo_m: 10"), std::string::npos);
}

TEST(Sweep, OnABaseSweepIsTheSweepWrittenOut) {
  // The base, in a folder of its own: its scenario file is relative to it.
  const fs::path dir = WriteSweep("on_base", R"(name: base_sweep
scenario: base.yaml
split_repeats: true
grid:
  controller.max_speed_mps: [0.5, 0.8]
  seeds.repeats: [1]
)")
                           .parent_path();
  const fs::path child_dir = dir / "variant";
  fs::create_directories(child_dir);
  std::ofstream(child_dir / "variant.yaml") << R"(name: variant
base: ../sweep.yaml
grid:
  seeds.repeats: [5]
  corridor_m: [1.2]
)";
  // What it stands for, written out.
  std::ofstream(dir / "written_out.yaml") << R"(name: variant
scenario: base.yaml
split_repeats: true
grid:
  controller.max_speed_mps: [0.5, 0.8]
  seeds.repeats: [5]
  corridor_m: [1.2]
)";
  const Sweep variant = LoadSweep(child_dir / "variant.yaml");
  const Sweep written = LoadSweep(dir / "written_out.yaml");
  // The base's grid keys keep their place with this file's values; new keys come after.
  EXPECT_EQ(variant.grid_keys, written.grid_keys);
  EXPECT_TRUE(variant.split_repeats);
  ASSERT_EQ(variant.runs.size(), 4u);  // 2 speeds x 2 repeat times
  ASSERT_EQ(variant.runs.size(), written.runs.size());
  for (std::size_t i = 0; i < variant.runs.size(); ++i) {
    EXPECT_EQ(variant.runs[i].id, written.runs[i].id);
    EXPECT_EQ(variant.runs[i].params, written.runs[i].params);
    EXPECT_EQ(variant.runs[i].teach_id, written.runs[i].teach_id);
  }
}

TEST(Sweep, ABaseSweepsErrorsNameItsFileAndABadChainIsRefused) {
  const fs::path dir =
      WriteSweep("bad_base", "name: b\nscenario: base.yaml\ngrid:\n  gain: [1]\n").parent_path();
  std::ofstream(dir / "child.yaml") << "name: c\nbase: sweep.yaml\n";
  std::string message = ErrorOf(dir / "child.yaml");
  EXPECT_NE(message.find((dir / "sweep.yaml").string() + ":4:"), std::string::npos) << message;
  std::ofstream(dir / "missing.yaml") << "name: m\nbase: nowhere.yaml\n";
  message = ErrorOf(dir / "missing.yaml");
  EXPECT_NE(message.find("missing.yaml:2:"), std::string::npos) << message;
  EXPECT_NE(message.find("'base'"), std::string::npos) << message;
  std::ofstream(dir / "unnamed.yaml") << "base: child.yaml\n";
  EXPECT_NE(ErrorOf(dir / "unnamed.yaml").find("'name'"), std::string::npos);
  // Two files that name each other: refused, not recursed into forever.
  std::ofstream(dir / "a.yaml") << "name: a\nbase: b.yaml\n";
  std::ofstream(dir / "b.yaml") << "name: b\nbase: a.yaml\n";
  message = ErrorOf(dir / "a.yaml");
  EXPECT_NE(message.find("no cycle"), std::string::npos) << message;
}

TEST(Sweep, InlineScenarioWithoutGridIsOneRun) {
  const Sweep sweep = LoadSweep(WriteSweep("inline", R"(name: inline
scenario:
  world: proving_ground
  teach: "2021-08-03 12:00"
  repeats: {datetimes: ["2021-08-03 12:00"]}
  route: {length_m: 4}
)"));
  ASSERT_EQ(sweep.runs.size(), 1u);
  EXPECT_EQ(sweep.runs[0].id.rfind("run-", 0), 0u) << sweep.runs[0].id;
  EXPECT_TRUE(sweep.runs[0].params.empty());
}

TEST(Sweep, ShardsPartitionTheRuns) {
  for (int count = 1; count <= 5; ++count) {
    std::vector<int> owners(13, 0);
    for (int index = 0; index < count; ++index) {
      for (std::size_t i = 0; i < owners.size(); ++i) {
        owners[i] += InShard(i, {.index = index, .count = count}) ? 1 : 0;
      }
    }
    for (std::size_t i = 0; i < owners.size(); ++i) EXPECT_EQ(owners[i], 1) << i << " of " << count;
  }
  const Shard shard = ParseShard("2/4");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 4);
  for (const char* bad : {"4/4", "-1/2", "1", "1/0", "a/b", "1/2x"}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
}

TEST(Sweep, UnknownKeyNamesFileLineAndField) {
  const fs::path file =
      WriteSweep("unknown", "name: u\nscenario: base.yaml\njobs: 3\ngrid: {seeds.teach: [1]}\n");
  const std::string error = ErrorOf(file);
  EXPECT_NE(error.find(file.string() + ":3:"), std::string::npos) << error;
  EXPECT_NE(error.find("'jobs'"), std::string::npos) << error;
}

TEST(Sweep, ABaseScenarioNameTheFileSystemCannotLookUpIsMissing) {
  // Found by fuzzing: a 5000-character name made the lookup throw a filesystem error (exit 1).
  const fs::path file =
      WriteSweep("long_name", "name: l\nscenario: " + std::string(5000, 'x') + "\n");
  const std::string error = ErrorOf(file);
  EXPECT_NE(error.find(file.string() + ":2:"), std::string::npos) << error.substr(0, 200);
  EXPECT_NE(error.find("field 'scenario' must be a scenario file or a mapping"), std::string::npos)
      << error.substr(0, 200);
}

TEST(Sweep, BadGridValueNamesTheSweepAndTheField) {
  const fs::path file = WriteSweep(
      "bad_value", "name: b\nscenario: base.yaml\ngrid:\n  controller.max_speed_mps: [0.5, 9]\n");
  const std::string error = ErrorOf(file);
  EXPECT_NE(error.find(file.string() + ":4:"), std::string::npos) << error;
  EXPECT_NE(error.find("max_speed_mps"), std::string::npos) << error;
  EXPECT_NE(error.find("(0.05, 3]"), std::string::npos) << error;
}

TEST(Sweep, MisspelledGridFieldIsAnError) {
  const fs::path file =
      WriteSweep("misspelled", "name: m\nscenario: base.yaml\ngrid:\n  controler.gain: [1]\n");
  const std::string error = ErrorOf(file);
  EXPECT_NE(error.find(file.string() + ":4:"), std::string::npos) << error;
  EXPECT_NE(error.find("controler"), std::string::npos) << error;
}

TEST(Sweep, GridValuesMustBeNonEmptyLists) {
  const fs::path file =
      WriteSweep("not_list", "name: n\nscenario: base.yaml\ngrid:\n  seeds.teach: 3\n");
  const std::string error = ErrorOf(file);
  EXPECT_NE(error.find(file.string() + ":4:"), std::string::npos) << error;
  EXPECT_NE(error.find("non-empty list"), std::string::npos) << error;
  const fs::path missing = WriteSweep("missing_base", "name: n\nscenario: nowhere.yaml\n");
  EXPECT_NE(ErrorOf(missing).find("nowhere.yaml"), std::string::npos) << ErrorOf(missing);
  const fs::path twice =
      WriteSweep("twice", "name: n\nscenario: base.yaml\ngrid:\n  seeds.teach: [1, 1]\n");
  EXPECT_NE(ErrorOf(twice).find("same run"), std::string::npos) << ErrorOf(twice);
}

TEST(Sweep, ShippedSweepsLoad) {
  const fs::path dir = fs::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "scenarios";
  EXPECT_EQ(LoadSweep(dir / "tune_controller.yaml").runs.size(), 9u);
  EXPECT_EQ(LoadSweep(dir / "tune_controller_quick.yaml").runs.size(), 4u);
  const Sweep paper = LoadSweep(dir / "sweep_paper_lighting_change.yaml");
  ASSERT_EQ(paper.runs.size(), 40u);  // one per repeat time of the paper
  EXPECT_EQ(paper.runs.front().params.at("repeat"), "2021-08-09 03:08");
  EXPECT_EQ(paper.runs.back().params.at("repeat"), "2021-08-03 22:18");
  EXPECT_EQ(LoadSweep(dir / "sweep_paper_quick.yaml").runs.size(), 6u);
  const Sweep learned = LoadSweep(dir / "sweep_paper_quick_learned.yaml");
  ASSERT_EQ(learned.runs.size(), 6u);
  EXPECT_EQ(learned.runs.front().params.at("localization_features"), "learned");
  EXPECT_NE(learned.runs.front().scenario_yaml.find("localization_features: learned"),
            std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("learned_input_divisor: 1"), std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("learned_keypoint_window: 4"),
            std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("keypoints_with_depth: true"),
            std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("reacquire_distance_m: 1.5"),
            std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("localization_min_inliers: 25"),
            std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("wheel_odometry: true"), std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("gyro: true"), std::string::npos);
  EXPECT_NE(learned.runs.front().scenario_yaml.find("vo_wheel_check: true"), std::string::npos);
  // Its dense variant: 2x2 windows and 4000 keypoints for the map and localization, everything
  // else the same, another teach.
  const Sweep dense = LoadSweep(dir / "studies/paper_quick_learned_dense/sweep.yaml");
  ASSERT_EQ(dense.runs.size(), learned.runs.size());
  for (std::size_t i = 0; i < dense.runs.size(); ++i) {
    nlohmann::json params = dense.runs[i].params;
    EXPECT_EQ(params.at("learned_keypoint_window"), 2);
    EXPECT_EQ(params.at("localization_max_features"), 4000);
    params.erase("localization_max_features");
    params["learned_keypoint_window"] = 4;
    EXPECT_EQ(params, learned.runs[i].params);
    EXPECT_NE(dense.runs[i].scenario_yaml.find("\nlearned_keypoint_window: 2\n"),
              std::string::npos);
    EXPECT_NE(dense.runs[i].scenario_yaml.find("\nlocalization_max_features: 4000\n"),
              std::string::npos);
    EXPECT_NE(dense.runs[i].teach_id, learned.runs[i].teach_id);
  }
  const Sweep learned_paper = LoadSweep(dir / "sweep_paper_lighting_change_learned.yaml");
  ASSERT_EQ(learned_paper.runs.size(), 40u);
  EXPECT_EQ(learned_paper.runs.back().params.at("localization_features"), "learned");
  EXPECT_EQ(learned_paper.runs.back().params.at("repeat"), "2021-08-03 22:18");
  EXPECT_NE(learned_paper.runs.back().scenario_yaml.find("wheel_odometry: true"),
            std::string::npos);
  // A variant of `base`: its runs with `fields` (grid keys) set, in the params and the scenario
  // file of each, other run ids, and the same teach or another.
  const auto expect_variant = [](const Sweep& variant, const Sweep& base,
                                 const nlohmann::json& fields, bool same_teach) {
    ASSERT_EQ(variant.runs.size(), base.runs.size());
    for (std::size_t i = 0; i < variant.runs.size(); ++i) {
      nlohmann::json params = variant.runs[i].params;
      for (const auto& [key, value] : fields.items()) {
        EXPECT_EQ(params.at(key), value) << key;
        params.erase(key);
        const std::size_t dot = key.find('.');
        const std::string line = dot == std::string::npos
                                     ? "\n" + key + ": " + value.dump() + "\n"
                                     : "\n  " + key.substr(dot + 1) + ": " + value.dump() + "\n";
        EXPECT_NE(variant.runs[i].scenario_yaml.find(line), std::string::npos) << key;
      }
      EXPECT_EQ(params, base.runs[i].params);
      EXPECT_NE(variant.runs[i].id, base.runs[i].id);
      EXPECT_EQ(variant.runs[i].teach_id == base.runs[i].teach_id, same_teach);
    }
    EXPECT_EQ(variant.runs.front().teach_id, variant.runs.back().teach_id);  // taught once
  };
  // Each variant's sweep lies in its study's folder.
  const std::map<std::string, std::string> study = {
      {"guided", "learned_guided"},
      {"guided_retry", "learned_guided_retry"},
      {"retry_reacquire_window", "learned_retry_reacquire_window"},
      {"wheel_scale", "learned_wheel_scale"},
      {"gyro_yaw", "learned_gyro_yaw_60m"},
      {"heading_gain", "learned_heading_gain"},
      {"ignore_retries", "learned_ignore_retries"}};
  const auto load = [&](const std::string& variant) {
    return LoadSweep(dir / "studies" / study.at(variant) / "sweep.yaml");
  };
  // The prior-check variants of the study: the same teach.
  expect_variant(load("guided"), learned_paper, {{"prior_check.guided_vo_m", 10}}, true);
  expect_variant(load("guided_retry"), learned_paper, {{"prior_check.guided_retry_vo_m", 10}},
                 true);
  const Sweep window = load("retry_reacquire_window");
  expect_variant(window, learned_paper,
                 {{"prior_check.guided_retry_vo_m", 10},
                  {"prior_check.guided_retry_reacquires", true},
                  {"prior_check.correction_window_m", 2}},
                 true);
  // VO scaled to the wheels, which changes the teach.
  const Sweep scaled = load("wheel_scale");
  expect_variant(scaled, window, {{"vo_wheel_scale", true}}, false);
  // VO's heading from the gyro and bounded reacquisitions: another teach again.
  const Sweep gyro = load("gyro_yaw");
  expect_variant(gyro, scaled, {{"vo_gyro_yaw", true}, {"prior_check.reacquire_max_m", 0.3}},
                 false);
  // The heading of localizations blended with the prior's, the check in the ground plane: the
  // same teach.
  const Sweep blended = load("heading_gain");
  expect_variant(blended, gyro, {{"prior_check.heading_gain", 0.1}, {"prior_check.planar", true}},
                 true);
  // The reacquisition bound past guided retries: the same teach.
  expect_variant(load("ignore_retries"), blended,
                 {{"prior_check.reacquire_max_ignores_retries", true}}, true);
}

}  // namespace
}  // namespace vtrb::scenarios
