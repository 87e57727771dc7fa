// Closed-loop runs that take minutes (label: slow).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "scenarios/runner.h"
#include "tests/fresh_dir.h"

namespace vtrb::scenarios {
namespace {

std::filesystem::path Shipped(const std::string& name) {
  return std::filesystem::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "scenarios" / name;
}

std::filesystem::path OutDir(const std::string& name) {
  return vtrb::testing::FreshDir("run_" + name);
}

/// A summary without its wall-clock times.
nlohmann::json WithoutWallTimes(nlohmann::json summary) {
  summary.erase("wall_s");
  for (auto& repeat : summary.at("repeats")) repeat.erase("wall_s");
  // Each check carries its repeat's wall time, for the JUnit report.
  if (summary.contains("expectations")) {
    for (auto& check : summary["expectations"].at("checks")) check.erase("time_s");
  }
  return summary;
}

TEST(RunnerSlow, SameScenarioTwiceGivesTheSameSummary) {
  const Scenario scenario = LoadScenario(Shipped("ci_smoke.yaml"));
  const auto a = RunScenario(scenario, {.out = OutDir("same_a")});
  const auto b = RunScenario(scenario, {.out = OutDir("same_b")});
  EXPECT_EQ(WithoutWallTimes(a).dump(), WithoutWallTimes(b).dump());
}

TEST(RunnerSlow, OracleLocalizationIsolatesTheController) {
  const Scenario scenario = LoadScenario(Shipped("ci_smoke.yaml"));
  const auto summary = RunScenario(scenario, {.out = OutDir("oracle"), .oracle = true});
  const auto& repeat = summary.at("repeats")[0];
  EXPECT_TRUE(repeat.at("autonomous").get<bool>());
  EXPECT_LT(repeat.at("rmse_m").get<double>(), 0.03);
}

}  // namespace
}  // namespace vtrb::scenarios
