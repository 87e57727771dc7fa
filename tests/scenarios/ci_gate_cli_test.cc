// vtrbench as a CI gate, run as a CI job would: expectations and exit codes of `run` and `sweep`,
// the JUnit and Markdown reports, `diff` against a baseline, and the shipped CI examples.

#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace {

namespace fs = std::filesystem;
using vtrb::testing::ReadFile;
using vtrb::testing::Result;
using vtrb::testing::RunCli;

const fs::path kRepo = fs::path(VTRB_TEST_DATA_DIR) / ".." / "..";

void Write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// ci_smoke cut to its first 6 m, with `expectations` (YAML text indented by two spaces).
std::string ShortSmoke(const std::string& expectations) {
  return "name: gate\nworld: campus\nteach: \"2021-08-03 12:00\"\n"
         "repeats: {datetimes: [\"2021-08-03 12:00\"]}\nroute: {from_m: 0, length_m: 6}\n"
         "features: orb\ncontroller: {type: mpc, max_speed_mps: 0.8}\nimages_per_repeat: 0\n" +
         (expectations.empty() ? "" : "expectations:\n" + expectations);
}

/// The <failure> elements of a JUnit document (-1 when it does not parse), and whether the
/// counts its suites and root give agree with them.
int CountFailures(const std::string& xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS) return -1;
  int failures = 0;
  for (auto* suite = document.RootElement()->FirstChildElement("testsuite"); suite != nullptr;
       suite = suite->NextSiblingElement("testsuite")) {
    int in_suite = 0;
    for (auto* c = suite->FirstChildElement("testcase"); c != nullptr;
         c = c->NextSiblingElement("testcase")) {
      in_suite += c->FirstChildElement("failure") != nullptr ? 1 : 0;
    }
    EXPECT_EQ(suite->IntAttribute("failures", -1), in_suite);
    failures += in_suite;
  }
  EXPECT_EQ(document.RootElement()->IntAttribute("failures", -1), failures);
  return failures;
}

TEST(CiGate, RunExitsZeroWhenExpectationsHoldAndThreeWhenOneFails) {
  const fs::path dir = vtrb::testing::FreshDir("ci_gate_run");
  Write(dir / "holds.yaml", ShortSmoke("  repeats:\n"
                                       "    - {name: every repeat, autonomous: true, "
                                       "max_rmse_m: 0.5, max_failure_rate: 0.5}\n"
                                       "  overall: {min_autonomous: 1}\n"));
  Write(dir / "fails.yaml", ShortSmoke("  repeats:\n"
                                       "    - {name: every repeat, autonomous: true, "
                                       "max_rmse_m: 0.5, max_failure_rate: 0.5}\n"
                                       "    - {name: noon, select: {from: \"11:00\", to: "
                                       "\"13:00\"}, min_median_inliers: 100000}\n"));
  const std::string teach = " --teach " + (dir / "teach").string();

  // Every bound held: exit 0, and the reports say so.
  const Result ok =
      RunCli("run " + (dir / "holds.yaml").string() + " --out " + (dir / "ok").string() + teach +
             " --junit " + (dir / "ok.xml").string() + " --summary-md " + (dir / "ok.md").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const nlohmann::json summary = ReadJson(dir / "ok" / "summary.json");
  // The formats' version and the writer's, as --version prints it.
  EXPECT_EQ(summary.at("format_version"), 1);
  EXPECT_EQ("vtrbench " + summary.at("vtrbench_version").get<std::string>() + "\n",
            RunCli("--version").output);
  ASSERT_TRUE(summary.contains("expectations")) << summary.dump(1);
  EXPECT_TRUE(summary.at("expectations").at("passed").get<bool>());
  EXPECT_EQ(summary.at("expectations").at("checks").size(), 4u);  // 3 on the repeat, 1 overall
  EXPECT_EQ(CountFailures(ReadFile(dir / "ok.xml")), 0) << ReadFile(dir / "ok.xml");
  EXPECT_EQ(ReadFile(dir / "ok.md").rfind("### vtrbench: all 4 expectations held", 0), 0u)
      << ReadFile(dir / "ok.md");
  // The effective scenario carries them.
  EXPECT_NE(ReadFile(dir / "ok" / "scenario.yaml").find("min_autonomous: 1"), std::string::npos);

  // The noon bound on median inliers cannot hold: exit 3, naming it; the run's outputs are whole.
  const Result failed =
      RunCli("run " + (dir / "fails.yaml").string() + " --out " + (dir / "failed").string() +
             teach + " --junit " + (dir / "failed.xml").string());
  EXPECT_EQ(failed.exit_code, 3) << failed.output;
  EXPECT_NE(failed.output.find("expectation failed: 12:00, noon: median_inliers = "),
            std::string::npos)
      << failed.output;
  EXPECT_NE(failed.output.find("bound >= 100000 inliers"), std::string::npos) << failed.output;
  EXPECT_TRUE(fs::exists(dir / "failed" / "summary.json"));
  EXPECT_FALSE(ReadJson(dir / "failed" / "summary.json").at("expectations").at("passed"));
  EXPECT_EQ(CountFailures(ReadFile(dir / "failed.xml")), 1) << ReadFile(dir / "failed.xml");
  EXPECT_NE(failed.output.find("the teach was loaded"), std::string::npos);  // one teach for both

  // Same scenario, seeds and teach: the same results, so diff finds nothing (exit 0).
  const Result same = RunCli("diff " + (dir / "ok").string() + " " + (dir / "failed").string());
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("\n0 regressions\n"), std::string::npos) << same.output;
  EXPECT_EQ(same.output.find("better"), std::string::npos) << same.output;
  EXPECT_EQ(same.output.find("worse"), std::string::npos) << same.output;
}

TEST(CiGate, VersionFlagPrintsTheVersion) {
  const Result version = RunCli("--version");
  EXPECT_EQ(version.exit_code, 0) << version.output;
  EXPECT_TRUE(std::regex_match(version.output, std::regex("vtrbench [0-9]+\\.[0-9]+\\.[0-9]+\n")))
      << version.output;
}

TEST(CiGate, BadExpectationsAreExitTwoAndOtherFailuresExitOne) {
  const fs::path dir = vtrb::testing::FreshDir("ci_gate_codes");
  Write(dir / "bad.yaml", ShortSmoke("  repeats:\n    - {name: a, max_failure_rate: 1.5}\n"));
  const Result bad =
      RunCli("run " + (dir / "bad.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(bad.output.rfind("error: " + (dir / "bad.yaml").string() + ":", 0), 0u) << bad.output;
  EXPECT_NE(bad.output.find("field 'expectations.repeats[0].max_failure_rate' must be in [0, 1]"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(dir / "out"));  // nothing written on bad input

  // An output folder that cannot be made (a file is in the way) is no input error: exit 1.
  Write(dir / "holds.yaml", ShortSmoke(""));
  Write(dir / "file", "not a folder");
  const Result internal =
      RunCli("run " + (dir / "holds.yaml").string() + " --out " + (dir / "file" / "out").string());
  EXPECT_EQ(internal.exit_code, 1) << internal.output;
  EXPECT_EQ(internal.output.rfind("internal error: ", 0), 0u) << internal.output;
}

/// A summary.json of two repeats.
nlohmann::json Summary(double rmse_1200, double inliers_2200, bool autonomous_2200) {
  const auto repeat = [](const std::string& label, double rmse, double inliers, bool autonomous) {
    return nlohmann::json{{"label", label},
                          {"datetime", "2021-08-03T" + label},
                          {"autonomous", autonomous},
                          {"rmse_m", rmse},
                          {"max_error_m", 0.2},
                          {"localization_attempts", 100},
                          {"localization_failures", 2},
                          {"vo_distance_during_failures_m", 1.0},
                          {"inliers", {{"median", inliers}}},
                          {"wall_s", 10.0}};
  };
  return {
      {"scenario", "s"},
      {"repeats", nlohmann::json::array({repeat("12:00", rmse_1200, 300.0, true),
                                         repeat("22:00", 0.05, inliers_2200, autonomous_2200)})}};
}

TEST(CiGate, DiffReportsBetterWorseAndRegressionsWithTolerances) {
  const fs::path dir = vtrb::testing::FreshDir("ci_gate_diff");
  Write(dir / "base" / "summary.json", Summary(0.030, 100.0, true).dump());
  Write(dir / "same" / "summary.json", Summary(0.030, 100.0, true).dump());
  Write(dir / "better" / "summary.json", Summary(0.020, 120.0, true).dump());
  Write(dir / "worse" / "summary.json", Summary(0.034, 95.0, true).dump());
  Write(dir / "lost" / "summary.json", Summary(0.030, 100.0, false).dump());
  const auto diff = [&](const std::string& name, const std::string& options = "") {
    return RunCli("diff " + (dir / "base").string() + " " + (dir / name).string() + options);
  };

  const Result same = diff("same");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("12:00                    rmse_m"), std::string::npos) << same.output;
  EXPECT_EQ(same.output.find("REGRESSION"), std::string::npos) << same.output;

  const Result better = diff("better");
  EXPECT_EQ(better.exit_code, 0) << better.output;
  EXPECT_TRUE(std::regex_search(better.output,
                                std::regex("12:00 +rmse_m +0.03 +0.02 +-0.01 +abs 0 +better")))
      << better.output;
  EXPECT_TRUE(std::regex_search(
      better.output, std::regex("22:00 +median_inliers +100 +120 +\\+20 +abs 0 +better")))
      << better.output;

  // Without tolerances any worsening is a regression: exit 3.
  const Result worse = diff("worse");
  EXPECT_EQ(worse.exit_code, 3) << worse.output;
  EXPECT_TRUE(std::regex_search(worse.output, std::regex("12:00 +rmse_m .* REGRESSION")))
      << worse.output;
  EXPECT_NE(worse.output.find("\n2 regressions\n"), std::string::npos) << worse.output;
  // With tolerances from the command line: 4 mm within 5 mm, 5 inliers within 10%.
  const Result tolerated =
      diff("worse", " --tolerance rmse_m=0.005 --tolerance median_inliers=10%");
  EXPECT_EQ(tolerated.exit_code, 0) << tolerated.output;
  EXPECT_TRUE(std::regex_search(tolerated.output, std::regex("12:00 +rmse_m .* abs 0.005 +worse")))
      << tolerated.output;
  EXPECT_TRUE(
      std::regex_search(tolerated.output, std::regex("22:00 +median_inliers .* rel 10% +worse")))
      << tolerated.output;
  // 5 fewer inliers of 100 are more than 4% fewer: a regression.
  EXPECT_EQ(diff("worse", " --tolerance rmse_m=0.005 --tolerance median_inliers=4%").exit_code, 3);
  // Tolerances from the baseline's scenario, overridden by the command line's; the new results'
  // own scenario cannot loosen them.
  const std::string tolerant =
      "name: s\nworld: campus\nteach: \"2021-08-03 12:00\"\n"
      "repeats: {datetimes: [\"2021-08-03 12:00\"]}\n"
      "expectations:\n  regression:\n    rmse_m: {abs: 0.01}\n    median_inliers: {rel: 0.1}\n";
  Write(dir / "tolerant" / "summary.json", Summary(0.030, 100.0, true).dump());
  Write(dir / "tolerant" / "scenario.yaml", tolerant);
  const Result within =
      RunCli("diff " + (dir / "tolerant").string() + " " + (dir / "worse").string());
  EXPECT_EQ(within.exit_code, 0) << within.output;
  EXPECT_EQ(RunCli("diff " + (dir / "tolerant").string() + " " + (dir / "worse").string() +
                   " --tolerance rmse_m=0.001")
                .exit_code,
            3);
  Write(dir / "worse" / "scenario.yaml", tolerant);
  EXPECT_EQ(diff("worse").exit_code, 3) << diff("worse").output;

  // A repeat that is no longer autonomous regresses whatever the other tolerances; so does one
  // missing from the new results.
  const Result lost = diff("lost", " --tolerance rmse_m=1");
  EXPECT_EQ(lost.exit_code, 3) << lost.output;
  EXPECT_TRUE(std::regex_search(lost.output, std::regex("22:00 +autonomous +1 +0 .* REGRESSION")))
      << lost.output;
  nlohmann::json one = Summary(0.030, 100.0, true);
  one.at("repeats").erase(1);
  Write(dir / "one" / "summary.json", one.dump());
  const Result missing = diff("one");
  EXPECT_EQ(missing.exit_code, 3) << missing.output;
  EXPECT_NE(missing.output.find("22:00: in the baseline, missing from the new results"),
            std::string::npos)
      << missing.output;

  // Bad input: exit 2 with one line naming what is wrong.
  const Result no_results = diff("nothing_here");
  EXPECT_EQ(no_results.exit_code, 2) << no_results.output;
  EXPECT_NE(no_results.output.find("holds neither summary.json"), std::string::npos);
  const Result bad_tolerance = diff("same", " --tolerance speed=1");
  EXPECT_EQ(bad_tolerance.exit_code, 2) << bad_tolerance.output;
  EXPECT_NE(bad_tolerance.output.find("--tolerance: 'speed=1'"), std::string::npos);
  nlohmann::json future = Summary(0.030, 100.0, true);
  future["format_version"] = 99;
  Write(dir / "future" / "summary.json", future.dump());
  const Result newer = diff("future");
  EXPECT_EQ(newer.exit_code, 2) << newer.output;
  EXPECT_NE(newer.output.find("format version 99"), std::string::npos) << newer.output;
  Write(dir / "broken" / "summary.json", "{\"repeats\": [{\"label\": \"12:00\"}]}");
  const Result broken = diff("broken");
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
  EXPECT_NE(broken.output.find("not a vtrbench summary"), std::string::npos) << broken.output;
}

TEST(CiGate, DiffComparesSweepsRunByRun) {
  const fs::path dir = vtrb::testing::FreshDir("ci_gate_diff_sweep");
  const auto sweep = [](double rmse) {
    return nlohmann::json{
        {"name", "w"},
        {"complete", true},
        {"runs",
         nlohmann::json::array({{{"id", "a-1"}, {"summary", Summary(rmse, 100.0, true)}},
                                {{"id", "b-2"}, {"summary", Summary(0.03, 100.0, true)}}})}};
  };
  Write(dir / "base" / "sweep.json", sweep(0.03).dump());
  Write(dir / "new" / "sweep.json", sweep(0.05).dump());
  const Result r = RunCli("diff " + (dir / "base").string() + " " + (dir / "new").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("a-1/12:00 +rmse_m .* REGRESSION")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("b-2/12:00 +rmse_m .* same"))) << r.output;
  // A sweep against a run is bad input.
  Write(dir / "run" / "summary.json", Summary(0.03, 100.0, true).dump());
  const Result mixed = RunCli("diff " + (dir / "base").string() + " " + (dir / "run").string());
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
}

TEST(CiGate, SweepChecksGroupBoundsOverItsSplitRepeatsAndExitsThree) {
  const fs::path dir = vtrb::testing::FreshDir("ci_gate_sweep");
  // Two repeats split into two runs; their group must have 3 autonomous repeats: it cannot.
  std::string scenario = ShortSmoke(
      "  repeats:\n    - {name: every repeat, autonomous: true}\n"
      "  overall: {min_autonomous: 3}\n");
  scenario = std::regex_replace(scenario, std::regex("datetimes: \\[\"2021-08-03 12:00\"\\]"),
                                "datetimes: [\"2021-08-03 12:00\", \"2021-08-03 12:30\"]");
  Write(dir / "gate.yaml", scenario);
  Write(dir / "sweep.yaml", "name: gate\nscenario: gate.yaml\nsplit_repeats: true\n");
  const Result r =
      RunCli("sweep " + (dir / "sweep.yaml").string() + " --out " + (dir / "out").string() +
             " --jobs 2 --junit " + (dir / "junit.xml").string() + " --summary-md " +
             (dir / "summary.md").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("(all repeats), all, overall: autonomous_repeats = 2 repeats, bound >= "
                          "3 repeats"),
            std::string::npos)
      << r.output;
  const nlohmann::json merged = ReadJson(dir / "out" / "sweep.json");
  EXPECT_EQ(merged.at("format_version"), 1);
  EXPECT_TRUE(merged.contains("vtrbench_version"));
  ASSERT_TRUE(merged.contains("expectations")) << merged.dump(1);
  EXPECT_FALSE(merged.at("expectations").at("passed").get<bool>());
  EXPECT_TRUE(merged.at("expectations").at("failed_runs").empty());  // each run's own bounds held
  ASSERT_EQ(merged.at("expectations").at("groups").size(), 1u);
  // Each run checked its repeat and not the group's bound.
  for (const auto& run : merged.at("runs")) {
    const auto& checks = run.at("summary").at("expectations").at("checks");
    ASSERT_EQ(checks.size(), 1u);
    EXPECT_EQ(checks[0].at("metric"), "autonomous");
  }
  // JUnit: one suite per run and one for the group; one failure.
  tinyxml2::XMLDocument junit;
  ASSERT_EQ(junit.Parse(ReadFile(dir / "junit.xml").c_str()), tinyxml2::XML_SUCCESS);
  int suites = 0;
  for (auto* s = junit.RootElement()->FirstChildElement("testsuite"); s != nullptr;
       s = s->NextSiblingElement("testsuite")) {
    ++suites;
  }
  EXPECT_EQ(suites, 3);
  EXPECT_EQ(CountFailures(ReadFile(dir / "junit.xml")), 1);
  const std::string md = ReadFile(dir / "summary.md");
  EXPECT_EQ(md.rfind("### vtrbench: 1 of 3 expectations failed", 0), 0u) << md;
  EXPECT_NE(md.find("| 12:30 | yes |"), std::string::npos) << md;
  EXPECT_NE(md.find("- gate (all repeats), all, overall: autonomous_repeats = 2 repeats"),
            std::string::npos)
      << md;

  // Rerun: nothing runs again, and the outcome is the same.
  const Result again =
      RunCli("sweep " + (dir / "sweep.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(again.exit_code, 3) << again.output;
  EXPECT_NE(again.output.find("ran 0, skipped 2 finished"), std::string::npos) << again.output;
}

/// The vtrbench command lines of a CI file's scripts (continuation lines joined).
std::vector<std::string> VtrbenchCommands(const YAML::Node& node) {
  std::vector<std::string> commands;
  if (node.IsMap()) {
    for (const auto& item : node) {
      for (auto& c : VtrbenchCommands(item.second)) commands.push_back(c);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      for (auto& c : VtrbenchCommands(item)) commands.push_back(c);
    }
  } else if (node.IsScalar()) {
    const std::string text = std::regex_replace(node.Scalar(), std::regex("\\\\\n\\s*"), " ");
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      const std::size_t at = line.find("vtrbench ");
      if (at != std::string::npos && line.find("/vtrbench ") != std::string::npos) {
        commands.push_back(line.substr(at));
      }
    }
  }
  return commands;
}

TEST(CiGate, ShippedCiExamplesAreYamlThatRunsRealVtrbenchCommands) {
  std::set<std::string> seen;
  for (const char* file : {"tools/ci/github-actions.yml", "tools/ci/gitlab-ci.yml"}) {
    YAML::Node document;
    ASSERT_NO_THROW(document = YAML::LoadFile((kRepo / file).string())) << file;
    const std::vector<std::string> commands = VtrbenchCommands(document);
    ASSERT_GE(commands.size(), 2u) << file;  // the run, and the diff against the baseline
    for (const std::string& command : commands) {
      std::istringstream words(command);
      std::string program;
      std::string subcommand;
      words >> program >> subcommand;
      seen.insert(subcommand);
      // The subcommand exists and takes every option the file gives it.
      const Result help = RunCli(subcommand + " --help");
      ASSERT_EQ(help.exit_code, 0) << file << ": " << command << "\n" << help.output;
      for (std::string word; words >> word;) {
        if (word.rfind("--", 0) == 0) {
          EXPECT_NE(help.output.find(word), std::string::npos) << file << ": " << word;
        }
      }
      // The scenario it runs is shipped.
      if (subcommand == "run") {
        const std::string scenario = command.substr(command.find("run ") + 4);
        EXPECT_TRUE(fs::exists(kRepo / scenario.substr(0, scenario.find(' ')))) << command;
      }
    }
  }
  EXPECT_TRUE(seen.contains("run"));
  EXPECT_TRUE(seen.contains("diff"));
}

}  // namespace
