// Runs the vtrbench executable as a user would and checks exit codes, messages and outputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace {

using vtrb::testing::Result;
using vtrb::testing::RunCli;

std::filesystem::path TempDir(const std::string& name) {
  return vtrb::testing::FreshDir("cli_" + name);
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

/// From a repeat's localizations.csv: the successful localizations more than 0.5 m or 5 deg off
/// the truth, and how many of them were taken.
std::pair<int, int> WrongLocalizationsIn(const std::filesystem::path& csv_path) {
  std::ifstream csv(csv_path);
  std::string line;
  std::getline(csv, line);  // the header
  int wrong = 0;
  int wrong_taken = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> fields = vtrb::testing::CsvFields(line);
    if (fields.size() < 8 || fields[3] != "1") continue;  // a failed attempt has no pose
    if (std::stod(fields[6]) > 0.5 || std::stod(fields[7]) > 5.0) {
      ++wrong;
      if (fields[4] == "1") ++wrong_taken;
    }
  }
  return {wrong, wrong_taken};
}

TEST(Cli, RenderWritesBothEyesPerTimeAndAContactSheet) {
  const auto out = TempDir("render");
  const Result r =
      RunCli("render --scene proving_ground --time 07:16,12:00 --at 5 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* dir : {"0716", "1200"}) {
    EXPECT_GT(std::filesystem::file_size(out / dir / "left.png"), 10000u) << dir;
    EXPECT_GT(std::filesystem::file_size(out / dir / "right.png"), 10000u) << dir;
  }
  EXPECT_TRUE(std::filesystem::exists(out / "contact_sheet.png"));
}

TEST(Cli, UnknownWorldNameIsExitTwoWithOneLine) {
  const Result r =
      RunCli("render --scene atlantis --time 12:00 --out " + TempDir("unknown").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.output), 1) << r.output;
  EXPECT_EQ(r.output.rfind("error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("atlantis"), std::string::npos) << r.output;
}

TEST(Cli, MissingWorldFileIsExitTwoNamingIt) {
  const Result r = RunCli("render --scene /nonexistent/w.yaml --time 12:00 --out " +
                          TempDir("missing").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/w.yaml"), std::string::npos) << r.output;
}

TEST(Cli, MalformedWorldFileIsExitTwoWithFileLineAndField) {
  const auto dir = TempDir("malformed");
  const auto world = dir / "broken.yaml";
  std::ofstream(world) << "name: broken\nroute: {points: [[0, 0], [10, 0]]}\nobjects:\n  - {kind: "
                          "box, size: [1, 1]}\n";
  const auto out = dir / "out";
  const Result r =
      RunCli("render --scene " + world.string() + " --time 12:00 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("broken.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("objects[0]"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "bad input must not write outputs";

  std::ofstream(world) << "name: broken\nroute: [[0, 0], [10, 0]\n";
  const Result syntax =
      RunCli("render --scene " + world.string() + " --time 12:00 --out " + out.string());
  EXPECT_EQ(syntax.exit_code, 2);
  EXPECT_NE(syntax.output.find("broken.yaml:"), std::string::npos) << syntax.output;
}

TEST(Cli, BadTimeAndDateAreExitTwo) {
  const auto out = TempDir("badtime").string();
  EXPECT_EQ(RunCli("render --scene proving_ground --time 25:00 --out " + out).exit_code, 2);
  EXPECT_EQ(RunCli("render --scene proving_ground --time noon --out " + out).exit_code, 2);
  EXPECT_EQ(
      RunCli("render --scene proving_ground --date 2021-02-30 --time 12:00 --out " + out).exit_code,
      2);
  EXPECT_EQ(RunCli("render --scene proving_ground --time 12:00 --at 5000 --out " + out).exit_code,
            2);
  EXPECT_EQ(RunCli("render --time 12:00 --out " + out).exit_code, 2);  // --scene missing
  EXPECT_EQ(RunCli("frobnicate").exit_code, 2);
}

TEST(Cli, RenderLightingAndCameraOptions) {
  const auto out = TempDir("render_options");
  const Result r = RunCli(
      "render --scene proving_ground --time 03:08 --headlights off --fog 0.02 --noise-seed 5 "
      "--effects off --out " +
      out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "0308" / "left.png"));
  // Bad values are exit 2 with one line naming the option.
  for (const std::string bad :
       {"--headlights dim", "--fog thick", "--fog 2", "--effects maybe", "--noise-seed -x"}) {
    const Result e = RunCli("render --scene proving_ground --time 03:08 " + bad + " --out " +
                            TempDir("render_bad").string());
    EXPECT_EQ(e.exit_code, 2) << bad << ": " << e.output;
    EXPECT_EQ(CountLines(e.output), 1) << e.output;
  }
}

TEST(Cli, SunPrintsElevationAndAzimuth) {
  const Result r =
      RunCli("sun --lat 43.7822 --lon -79.4661 --utc-offset -4 --datetime \"2021-08-03 19:57\"");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output);
  EXPECT_NEAR(json.at("elevation_deg").get<double>(), 6.084, 0.5);
  EXPECT_NEAR(json.at("azimuth_deg").get<double>(), 288.090, 0.5);
  EXPECT_EQ(RunCli("sun --lat 95 --lon 0 --utc-offset 0 --datetime \"2021-08-03 12:00\"").exit_code,
            2);
  EXPECT_EQ(RunCli("sun --lat 45 --lon 0 --utc-offset 0 --datetime yesterday").exit_code, 2);
}

TEST(Cli, RenderWorksForEveryShippedWorld) {
  for (const char* world : {"campus", "field", "parking_lot", "offroad", "train_meadow",
                            "train_yard", "proving_ground"}) {
    const auto out = TempDir(std::string("render_") + world);
    const Result r = RunCli(std::string("render --scene ") + world +
                            " --time 12:00 --at 10 --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << world << ": " << r.output;
    // A real image: compressed PNG of a textured view is tens of kilobytes.
    EXPECT_GT(std::filesystem::file_size(out / "1200" / "left.png"), 50000u) << world;
  }
}

TEST(Cli, WorldReportsADrivableRouteAndDrawsAMap) {
  const auto out = TempDir("world");
  const Result r = RunCli("world --scene parking_lot --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = nlohmann::json::parse(r.output);
  EXPECT_TRUE(report.at("drivable").get<bool>());
  EXPECT_NEAR(report.at("route_length_m").get<double>(), 218.0, 5.0);
  EXPECT_GE(report.at("min_clearance_m").get<double>(), 0.97);
  EXPECT_GT(std::filesystem::file_size(out / "map.png"), 5000u);
  EXPECT_TRUE(std::filesystem::exists(out / "world.json"));
  // Another seed moves the generated cars and trees: another report.
  const Result other = RunCli("world --scene parking_lot --seed 5 --out " + out.string() + "_5");
  ASSERT_EQ(other.exit_code, 0) << other.output;
  EXPECT_NE(nlohmann::json::parse(other.output).at("objects"), report.at("objects"));
}

TEST(Cli, WorldWithABadGeneratorIsExitTwoNamingFileLineAndField) {
  const auto dir = TempDir("bad_generator");
  const auto world = dir / "broken.yaml";
  std::ofstream(world) << "name: broken\nroute: {points: [[0, 0], [10, 0]]}\ngenerate:\n"
                       << "  - {layout: scatter, object: {kind: bush}, count: many, region: "
                          "[0, 0, 5, 5]}\n";
  const Result r = RunCli("world --scene " + world.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(CountLines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("broken.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("generate[0].count"), std::string::npos) << r.output;
}

TEST(Cli, BenchReportsMedianMillisecondsPerStage) {
  const Result r = RunCli("bench --features orb --frames 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output);
  for (const char* stage :
       {"render_ms", "stereo_ms", "extract_ms", "match_ms", "ransac_ms", "control_ms"}) {
    EXPECT_GT(json.at(stage).get<double>(), 0.0) << stage;
  }
  const Result bad = RunCli("bench --features surf --frames 3");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(CountLines(bad.output), 1) << bad.output;
  const Result bad_window = RunCli("bench --features learned --learned-keypoint-window 12");
  EXPECT_EQ(bad_window.exit_code, 2) << bad_window.output;
  EXPECT_NE(bad_window.output.find("learned_keypoint_window"), std::string::npos)
      << bad_window.output;
  const Result bad_budget = RunCli("bench --features orb --max-features 0 --frames 3");
  EXPECT_EQ(bad_budget.exit_code, 2) << bad_budget.output;
  EXPECT_NE(bad_budget.output.find("--max-features"), std::string::npos) << bad_budget.output;
}

TEST(Cli, RunCiSmokeTeachesAndRepeatsAutonomously) {
  const auto out = TempDir("run_smoke");
  const std::string scenario = std::string(VTRB_TEST_DATA_DIR) + "/../../scenarios/ci_smoke.yaml";
  const Result r = RunCli("run " + scenario + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("autonomous"), std::string::npos) << r.output;  // the table
  // summary.json with the keys the checks rely on.
  std::ifstream in(out / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary.at("scenario"), "ci_smoke");
  EXPECT_EQ(summary.at("scene"), "campus");
  EXPECT_NEAR(summary.at("teach").at("distance_m").get<double>(), 25.0, 1.0);
  EXPECT_GT(summary.at("teach").at("keyframes").get<int>(), 40);  // one per ~0.3 m
  // The taught map's VO drift over 10 m windows: at noon on the track, within a few percent.
  const auto& drift = summary.at("teach").at("map_drift");
  EXPECT_EQ(drift.at("window_m").get<double>(), 10.0);
  EXPECT_GT(drift.at("max_percent").get<double>(), 0.0);
  EXPECT_LT(drift.at("max_percent").get<double>(), 3.0);
  EXPECT_GT(drift.at("median_percent").get<double>(), 0.0);
  EXPECT_LT(drift.at("median_percent").get<double>(), 3.0);
  EXPECT_GT(drift.at("max_m").get<double>(), 0.0);
  EXPECT_LT(drift.at("max_m").get<double>(), 0.3);  // 3% of the 10 m window
  EXPECT_GE(drift.at("at_m").get<double>(), 0.0);
  EXPECT_LE(drift.at("at_m").get<double>(), 15.0);  // a window starts at most 25 - 10 m in
  ASSERT_EQ(summary.at("repeats").size(), 1u);
  const auto& repeat = summary.at("repeats")[0];
  for (const char* key : {"label", "datetime", "features", "completed", "autonomous", "distance_m",
                          "rmse_m", "max_error_m", "localization_attempts", "localization_failures",
                          "vo_distance_during_failures_m", "inliers", "sim_s", "wall_s"}) {
    EXPECT_TRUE(repeat.contains(key)) << key;
  }
  EXPECT_EQ(repeat.at("datetime"), "2021-08-03T12:00");
  EXPECT_TRUE(repeat.at("autonomous").get<bool>());
  // It stopped at the taught path's end on the ground (the tracker stops within 0.3 m of it).
  EXPECT_TRUE(repeat.at("reached_end").get<bool>());
  EXPECT_LT(repeat.at("end_error_m").get<double>(), 0.4);
  // At noon on the taught conditions: tracking within 5 cm RMSE, every localization succeeds.
  EXPECT_LT(repeat.at("rmse_m").get<double>(), 0.05);
  EXPECT_EQ(repeat.at("localization_failures").get<int>(), 0);
  EXPECT_GT(repeat.at("localization_attempts").get<int>(), 40);
  EXPECT_GT(repeat.at("inliers").at("median").get<double>(), 50.0);
  // The other outputs.
  for (const char* file :
       {"scenario.yaml", "map.vtrbmap", "repeat_0/frames.csv", "repeat_0/trajectory_estimated.tum",
        "repeat_0/trajectory_true.tum", "repeat_0/left_0.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  // The tables streamed while the repeat ran were renamed at its end: no partial file is left.
  for (const auto& entry : std::filesystem::directory_iterator(out / "repeat_0")) {
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
  }
  // localizations.csv: a row per attempt, each taken, its pose within 10 cm and 1 deg of the
  // truth at noon.
  std::ifstream csv(out / "repeat_0" / "localizations.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line,
            "t_s,vertex,inliers,success,taken,refused,error_m,error_deg,prior_error_m,"
            "prior_error_deg,guided,retry,reacquired");
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) {
      v.push_back(field.empty() ? std::nan("") : std::stod(field));  // empty: no pose
    }
    ASSERT_EQ(v.size(), 13u) << line;
    EXPECT_EQ(v[3], 1.0) << line;
    EXPECT_EQ(v[4], 1.0) << line;
    // The first unguided, the rest guided by the prior of the one taken before; no retries (off)
    // and no reacquisitions (none refused).
    EXPECT_EQ(v[10], rows == 0 ? 0.0 : 1.0) << line;
    EXPECT_EQ(v[11], 0.0) << line;
    EXPECT_EQ(v[12], 0.0) << line;
    EXPECT_LT(v[6], 0.10) << line;
    EXPECT_LT(v[7], 1.0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, repeat.at("localization_attempts").get<int>());
  // None of them is wrong (more than 0.5 m or 5 deg off), as the summary counts too.
  EXPECT_EQ(WrongLocalizationsIn(out / "repeat_0" / "localizations.csv"), std::pair(0, 0));
  EXPECT_EQ(repeat.at("wrong_localizations").get<int>(), 0);
  EXPECT_EQ(repeat.at("wrong_localizations_taken").get<int>(), 0);
  // The shipped expectations held (exit 0 above): 6 bounds on the repeat, 1 overall.
  EXPECT_TRUE(summary.at("expectations").at("passed").get<bool>()) << summary.dump(1);
  EXPECT_EQ(summary.at("expectations").at("checks").size(), 7u);
}

TEST(Cli, RunWithOtherLocalizationFeaturesMapsAndLocalizesWithThem) {
  // ORB for VO, SIFT for the map and localization, 8 m at noon: the map holds SIFT features, and
  // every live keyframe localizes against them.
  const auto out = TempDir("run_loc_features");
  std::ofstream(out / "mixed.yaml")
      << "name: mixed\nworld: campus\nteach: \"2021-08-03 12:00\"\n"
         "repeats:\n  datetimes: [\"2021-08-03 12:00\"]\nroute: {from_m: 0, length_m: 8}\n"
         "features: orb\nlocalization_features: sift\nimages_per_repeat: 0\n";
  const Result r =
      RunCli("run " + (out / "mixed.yaml").string() + " --out " + (out / "o").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "o" / "summary.json");
  const auto repeat = nlohmann::json::parse(in).at("repeats").at(0);
  EXPECT_EQ(repeat.at("features"), "sift");
  EXPECT_TRUE(repeat.at("autonomous").get<bool>());
  EXPECT_EQ(repeat.at("localization_failures").get<int>(), 0);
  EXPECT_GT(repeat.at("localization_attempts").get<int>(), 10);
  EXPECT_GT(repeat.at("inliers").at("median").get<double>(), 50.0);
}

/// A summary without what differs between runs of one scenario: wall-clock times and whether
/// the teach was loaded.
nlohmann::json Comparable(nlohmann::json summary) {
  summary.erase("wall_s");
  summary.at("teach").erase("loaded");
  for (auto& repeat : summary.at("repeats")) repeat.erase("wall_s");
  return summary;
}

nlohmann::json SummaryOf(const std::filesystem::path& out) {
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

TEST(Cli, RunsSharingATeachFolderTeachOnceAndRepeatAsIfTheyHadTaught) {
  const auto dir = TempDir("run_teach_folder");
  const std::string tiny =
      "world: proving_ground\n"
      "repeats: {datetimes: [\"2021-08-03 12:00\", \"2021-08-03 19:57\"]}\n"
      "route: {from_m: 0, length_m: 4}\nfeatures: orb\ncamera_rate_hz: 5\nimages_per_repeat: 0\n";
  const std::string noon = "teach: \"2021-08-03 12:00\"\n";
  std::ofstream(dir / "tiny.yaml") << "name: tiny\n" << noon << tiny;
  // Another controller and another prior check: only the repeats change.
  std::ofstream(dir / "slow.yaml")
      << "name: slow\n"
      << noon << tiny
      << "controller: {type: mpc, max_speed_mps: 0.5}\nprior_check: {max_correction_m: 0.5}\n";
  const auto run = [&](const std::string& scenario, const std::string& out,
                       const std::string& teach) {
    return RunCli("run " + (dir / scenario).string() + " --out " + (dir / out).string() +
                  (teach.empty() ? "" : " --teach " + (dir / teach).string()));
  };

  const Result alone = run("tiny.yaml", "alone", "");
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const Result first = run("tiny.yaml", "first", "teach");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "teach" / "teach.json"));
  EXPECT_FALSE(SummaryOf(dir / "first").at("teach").at("loaded").get<bool>());
  const Result again = run("tiny.yaml", "again", "teach");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("the teach was loaded from"), std::string::npos) << again.output;
  EXPECT_TRUE(SummaryOf(dir / "again").at("teach").at("loaded").get<bool>());

  // A loaded teach repeats exactly as a driven one: the same numbers, frames and map.
  EXPECT_EQ(Comparable(SummaryOf(dir / "again")).dump(),
            Comparable(SummaryOf(dir / "alone")).dump());
  EXPECT_EQ(Comparable(SummaryOf(dir / "first")).dump(),
            Comparable(SummaryOf(dir / "alone")).dump());
  for (const char* file : {"map.vtrbmap", "teach_path.csv", "repeat_1/frames.csv",
                           "repeat_1/localizations.csv", "repeat_1/trajectory_estimated.tum"}) {
    const std::string bytes = vtrb::testing::ReadFile(dir / "alone" / file);
    EXPECT_FALSE(bytes.empty()) << file;
    EXPECT_EQ(vtrb::testing::ReadFile(dir / "again" / file), bytes) << file;
  }

  // The summary counts the wrong localizations of localizations.csv, in each repeat.
  const nlohmann::json alone_summary = SummaryOf(dir / "alone");
  for (int r = 0; r < 2; ++r) {
    const auto& repeat = alone_summary.at("repeats").at(r);
    const auto [wrong, wrong_taken] =
        WrongLocalizationsIn(dir / "alone" / ("repeat_" + std::to_string(r)) / "localizations.csv");
    EXPECT_EQ(repeat.at("wrong_localizations").get<int>(), wrong) << r;
    EXPECT_EQ(repeat.at("wrong_localizations_taken").get<int>(), wrong_taken) << r;
  }

  // The teach settings hold the prior check at its defaults, whatever the scenario's; a teach file
  // of version 1 (which keyed its settings otherwise) is refused, naming the file and the version.
  const nlohmann::json saved =
      nlohmann::json::parse(vtrb::testing::ReadFile(dir / "teach" / "teach.json"));
  EXPECT_EQ(saved.at("version"), 3);
  EXPECT_NE(
      saved.at("settings").get<std::string>().find("\nprior_check:\n  max_correction_m: 0.3\n"),
      std::string::npos);
  std::filesystem::copy(dir / "teach", dir / "legacy", std::filesystem::copy_options::recursive);
  nlohmann::json legacy = saved;
  legacy["version"] = 1;
  std::ofstream(dir / "legacy" / "teach.json") << legacy.dump();
  const Result old_teach = run("tiny.yaml", "old_teach", "legacy");
  EXPECT_EQ(old_teach.exit_code, 2) << old_teach.output;
  EXPECT_NE(old_teach.output.find("teach.json: teach file version 1, this build reads version 3"),
            std::string::npos)
      << old_teach.output;

  // The runs' maps are the teach folder's, linked.
  EXPECT_TRUE(
      std::filesystem::equivalent(dir / "again" / "map.vtrbmap", dir / "teach" / "map.vtrbmap"));
  EXPECT_FALSE(
      std::filesystem::equivalent(dir / "alone" / "map.vtrbmap", dir / "teach" / "map.vtrbmap"));

  // Other repeat settings share the teach.
  const Result slow = run("slow.yaml", "slow", "teach");
  ASSERT_EQ(slow.exit_code, 0) << slow.output;
  const nlohmann::json slow_summary = SummaryOf(dir / "slow");
  EXPECT_TRUE(slow_summary.at("teach").at("loaded").get<bool>());
  EXPECT_TRUE(slow_summary.at("repeats")[0].at("autonomous").get<bool>());
  EXPECT_GT(slow_summary.at("repeats")[0].at("sim_s").get<double>(),
            SummaryOf(dir / "alone").at("repeats")[0].at("sim_s").get<double>());

  // Another teach time: the folder holds another teach, exit 2 naming its file.
  std::ofstream(dir / "dusk.yaml") << "name: dusk\nteach: \"2021-08-03 19:57\"\n" << tiny;
  const Result other = run("dusk.yaml", "dusk", "teach");
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_EQ(CountLines(other.output), 1) << other.output;
  EXPECT_NE(other.output.find((dir / "teach" / "teach.json").string()), std::string::npos)
      << other.output;
  EXPECT_NE(other.output.find("other settings ('teach: \"2021-08-03 19:57\"' here, 'teach: "
                              "\"2021-08-03 12:00\"' there)"),
            std::string::npos)
      << other.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "dusk" / "summary.json"));

  // A folder that records this teach as failed: exit 1 at once, naming the record and the error,
  // without teaching again.
  const std::string text = vtrb::testing::ReadFile(dir / "teach" / "teach.json");
  std::filesystem::create_directories(dir / "failed");
  std::ofstream(dir / "failed" / "teach_failed.json") << nlohmann::json{
      {"format", "vtrbench failed teach"},
      {"error", "teach did not reach the route's end"},
      {"settings",
       nlohmann::json::parse(text).at("settings")}}.dump();
  const Result failed = run("tiny.yaml", "after_failure", "failed");
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_NE(failed.output.find((dir / "failed" / "teach_failed.json").string() +
                               ": this teach failed in an earlier run (teach did not reach the "
                               "route's end); delete the file to teach again"),
            std::string::npos)
      << failed.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "failed" / "teach.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "after_failure" / "summary.json"));

  // A damaged teach file: exit 2 naming it.
  std::ofstream(dir / "teach" / "teach.json") << text.substr(0, text.size() / 2);
  const Result damaged = run("tiny.yaml", "damaged", "teach");
  EXPECT_EQ(damaged.exit_code, 2) << damaged.output;
  EXPECT_NE(damaged.output.find("teach.json: not valid JSON"), std::string::npos) << damaged.output;
}

TEST(Cli, RunWithABadScenarioIsExitTwoNamingFileLineAndField) {
  const auto dir = TempDir("run_bad");
  const auto scenario = dir / "bad.yaml";
  std::ofstream(scenario) << "name: bad\nworld: campus\nteach: \"2021-08-03 12:00\"\n"
                          << "repeats: {datetimes: [\"2021-08-03 03:00\"]}\ncorridor_m: -1\n";
  const Result r = RunCli("run " + scenario.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(CountLines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:5:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("corridor_m"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "summary.json"));

  // A key given twice, and a key that is no string: exit 2 (not 1), one line with the place.
  const std::string start = "name: bad\nworld: campus\nteach: \"2021-08-03 12:00\"\n";
  std::ofstream(dir / "twice.yaml") << start << "repeats: {datetimes: [\"2021-08-03 03:00\"]}\n"
                                    << "corridor_m: 1\ncorridor_m: 2\n";
  const Result twice =
      RunCli("run " + (dir / "twice.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_EQ(CountLines(twice.output), 1) << twice.output;
  EXPECT_NE(
      twice.output.find("twice.yaml:6:1: field 'corridor_m' is given twice (first at line 5)"),
      std::string::npos)
      << twice.output;
  std::ofstream(dir / "key.yaml") << start << "repeats: {datetimes: [\"2021-08-03 03:00\"]}\n"
                                  << "[1, 2]: 3\n";
  const Result key =
      RunCli("run " + (dir / "key.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(key.exit_code, 2) << key.output;
  EXPECT_NE(key.output.find("key.yaml:5:1: the document has a key that is not a string"),
            std::string::npos)
      << key.output;
}

}  // namespace

namespace {

TEST(Cli, TrainWithBadInputIsExitTwoNamingTheFileAndField) {
  const auto dir = TempDir("train_bad");
  const auto config = dir / "train.yaml";
  std::ofstream(config) << "width: 8\nlearning_rat: 0.001\n";
  const Result unknown = RunCli("train " + config.string() + " --data " + dir.string() + " --out " +
                                (dir / "out").string());
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_EQ(CountLines(unknown.output), 1) << unknown.output;
  EXPECT_NE(unknown.output.find("train.yaml:2"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("learning_rat"), std::string::npos) << unknown.output;

  std::ofstream(config) << "width: 8\ncrop_width: 100\n";
  const Result range = RunCli("train " + config.string() + " --data " + dir.string() + " --out " +
                              (dir / "out").string());
  EXPECT_EQ(range.exit_code, 2) << range.output;
  EXPECT_NE(range.output.find("crop_width"), std::string::npos) << range.output;

  // A folder without dataset.json is not a dataset.
  std::ofstream(config) << "width: 8\n";
  const Result no_data = RunCli("train " + config.string() + " --data " + dir.string() + " --out " +
                                (dir / "out").string());
  EXPECT_EQ(no_data.exit_code, 2) << no_data.output;
  EXPECT_NE(no_data.output.find("dataset.json"), std::string::npos) << no_data.output;
}

TEST(Cli, LearnedFeaturesWithACorruptModelAreExitTwoNamingIt) {
  const auto dir = TempDir("learned_corrupt");
  const auto model = dir / "model.pt";
  std::ofstream(model) << "garbage";
  const Result r =
      RunCli("bench --features learned --frames 3", "VTRB_LEARNED_MODEL=" + model.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(model.string()), std::string::npos) << r.output;
}

TEST(Cli, ExportModelWritesATorchScriptModuleThatTorchscriptFeaturesRun) {
  const auto dir = TempDir("export_model");
  const std::string weights =
      std::string(VTRB_TEST_DATA_DIR) + "/reference_unet/weights.pth";  // published layout
  const auto module = dir / "exported.pt";
  const Result r = RunCli("export-model " + weights + " --out " + module.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(module));
  // The module runs as `features: torchscript`, and the weights as `features: learned`.
  const Result bench = RunCli("bench --features torchscript --model " + module.string() +
                              " --frames 3 --size 256x192");
  EXPECT_EQ(bench.exit_code, 0) << bench.output;
  const Result learned =
      RunCli("bench --features learned --model " + weights + " --frames 3 --size 256x192");
  EXPECT_EQ(learned.exit_code, 0) << learned.output;
  const Result missing = RunCli("bench --features torchscript --frames 3");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("'model'"), std::string::npos) << missing.output;
  const Result bad =
      RunCli("export-model " + (dir / "none.pth").string() + " --out " + (dir / "x.pt").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("none.pth"), std::string::npos) << bad.output;
}

}  // namespace
