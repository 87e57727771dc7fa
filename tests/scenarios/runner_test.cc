// RunScenario's outputs when a run stops between repeats.
#include "scenarios/runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "localization/map/pose_graph.h"
#include "tests/fresh_dir.h"

namespace vtrb::scenarios {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) { return vtrb::testing::FreshDir("runner_" + name); }

nlohmann::json JsonFile(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// A repeat's summary row without its wall-clock time.
nlohmann::json WithoutWallTime(nlohmann::json repeat) {
  repeat.erase("wall_s");
  return repeat;
}

struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TEST(Runner, ACrashKeepsTheSummaryOfTheRepeatsItFinished) {
  const fs::path dir = TempDir("crash");
  std::ofstream(dir / "tiny.yaml")
      << "name: tiny\nworld: proving_ground\nteach: \"2021-08-03 12:00\"\n"
         "repeats: {datetimes: [\"2021-08-03 12:00\", \"2021-08-03 19:57\"]}\n"
         "route: {from_m: 0, length_m: 4}\nfeatures: orb\ncamera_rate_hz: 5\n"
         "images_per_repeat: 0\n";
  const Scenario scenario = LoadScenario(dir / "tiny.yaml");
  ASSERT_EQ(scenario.repeats.size(), 2u);
  const fs::path out = dir / "out";

  // Stopped as the second repeat begins: the first repeat's row is kept, no summary.json yet.
  const std::string second = "repeat " + scenario.repeats[1].label;
  bool reached_second = false;
  EXPECT_THROW(RunScenario(scenario, {.out = out,
                                      .teach_dir = dir / "teach",
                                      .progress =
                                          [&](double, const std::string& status) {
                                            if (status != second) return;
                                            reached_second = true;
                                            throw Stopped("stopped");
                                          }}),
               Stopped);
  ASSERT_TRUE(reached_second);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  ASSERT_TRUE(fs::exists(out / "summary.json.partial"));
  const nlohmann::json partial = JsonFile(out / "summary.json.partial");
  ASSERT_EQ(partial.at("repeats").size(), 1u);
  EXPECT_EQ(partial.at("repeats")[0].at("label"), scenario.repeats[0].label);
  EXPECT_EQ(partial.at("scenario"), "tiny");
  EXPECT_TRUE(fs::exists(out / "repeat_0" / "frames.csv"));
  EXPECT_TRUE(fs::exists(out / "repeat_1" / "frames.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "repeat_1" / "frames.csv"));

  // Run again into the same folder: summary.json with both repeats, the first one as before, and
  // no partial summary left.
  const nlohmann::json summary = RunScenario(scenario, {.out = out, .teach_dir = dir / "teach"});
  EXPECT_FALSE(fs::exists(out / "summary.json.partial"));
  const nlohmann::json written = JsonFile(out / "summary.json");
  EXPECT_EQ(written, summary);
  ASSERT_EQ(written.at("repeats").size(), 2u);
  EXPECT_TRUE(written.at("teach").at("loaded").get<bool>());   // saved by the first run
  EXPECT_TRUE(written.at("teach").at("map_drift").is_null());  // 4 m: no 10 m window
  EXPECT_EQ(WithoutWallTime(written.at("repeats")[0]).dump(),
            WithoutWallTime(partial.at("repeats")[0]).dump());
  EXPECT_TRUE(fs::exists(out / "repeat_1" / "frames.csv"));
}

TEST(Runner, LocalizationMaxFeaturesBoundsTheMapsKeypointsAndLeavesVoAlone) {
  const fs::path dir = TempDir("budget");
  const std::string head =
      "world: proving_ground\nteach: \"2021-08-03 12:00\"\n"
      "repeats: {datetimes: [\"2021-08-03 12:00\"]}\n"
      "route: {from_m: 0, length_m: 4}\nfeatures: orb\ncamera_rate_hz: 5\n"
      "images_per_repeat: 0\n";
  std::ofstream(dir / "default.yaml") << "name: default\n" << head;
  std::ofstream(dir / "budget.yaml") << "name: budget\n"
                                     << head << "localization_max_features: 40\n";
  const auto run = [&](const std::string& name) {
    const fs::path out = dir / name;
    const nlohmann::json summary = RunScenario(LoadScenario(dir / (name + ".yaml")), {.out = out});
    std::size_t most = 0;
    const localization::PoseGraph map = localization::LoadPoseGraph(out / "map.vtrbmap");
    for (const auto& [id, vertex] : map.vertices()) {
      if (id.run == localization::PoseGraph::kTeachRun) {
        most = std::max(most, vertex.features.features.keypoints.size());
      }
    }
    return std::pair{summary, most};
  };
  const auto [default_summary, default_most] = run("default");
  const auto [budget_summary, budget_most] = run("budget");
  EXPECT_GT(default_most, 40u);  // the budget binds
  EXPECT_LE(budget_most, 40u);
  EXPECT_GT(budget_most, 0u);
  // VO keeps its 1000 keypoints: the teach takes the same keyframes over the same distance.
  EXPECT_EQ(budget_summary.at("teach").at("keyframes"),
            default_summary.at("teach").at("keyframes"));
  EXPECT_DOUBLE_EQ(budget_summary.at("teach").at("distance_m").get<double>(),
                   default_summary.at("teach").at("distance_m").get<double>());
}

}  // namespace
}  // namespace vtrb::scenarios
