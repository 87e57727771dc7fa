// Runs `vtrbench sweep` as a user would, on tiny closed-loop runs (3 m of the proving ground):
// parallel jobs, skipping finished runs, shards and their merge, a kill and a restart, bad input.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace {

using vtrb::testing::ReadFile;
using vtrb::testing::Result;
using vtrb::testing::RunCli;

namespace fs = std::filesystem;

/// Lines of runs/<id>/attempts.log that record a start.
int Starts(const fs::path& run_dir) {
  std::ifstream in(run_dir / "attempts.log");
  int starts = 0;
  for (std::string line; std::getline(in, line);) starts += line.rfind("start ", 0) == 0 ? 1 : 0;
  return starts;
}

/// The run directories of a sweep's output, by id.
std::map<std::string, fs::path> RunDirs(const fs::path& out) {
  std::map<std::string, fs::path> dirs;
  if (!fs::exists(out / "runs")) return dirs;
  for (const auto& entry : fs::directory_iterator(out / "runs")) {
    dirs[entry.path().filename().string()] = entry.path();
  }
  return dirs;
}

/// A fresh directory with a tiny base scenario and a sweep over `grid` (YAML lines).
fs::path WriteSweep(const std::string& name, const std::string& grid) {
  const fs::path dir = vtrb::testing::FreshDir("sweep_cli_" + name);
  std::ofstream(dir / "tiny.yaml") << R"(name: tiny
world: proving_ground
teach: "2021-08-03 12:00"
repeats: {datetimes: ["2021-08-03 12:00"]}
route: {from_m: 0, length_m: 3}
features: orb
camera_rate_hz: 5
images_per_repeat: 1
)";
  std::ofstream(dir / "sweep.yaml") << "name: " << name << "\nscenario: tiny.yaml\ngrid:\n" << grid;
  return dir / "sweep.yaml";
}

TEST(SweepCli, ParallelJobsFinishEveryRunThenARerunSkipsThemAndTheReportShowsTheBest) {
  const fs::path file = WriteSweep("parallel", "  controller.max_speed_mps: [0.6, 0.8]\n");
  const fs::path out = file.parent_path() / "out";
  const Result r = RunCli("sweep " + file.string() + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ran 2, skipped 0"), std::string::npos) << r.output;

  // Merged: both runs with their parameters and summaries.
  const nlohmann::json merged = nlohmann::json::parse(ReadFile(out / "sweep.json"));
  EXPECT_TRUE(merged.at("complete").get<bool>());
  ASSERT_EQ(merged.at("runs").size(), 2u);
  EXPECT_DOUBLE_EQ(merged["runs"][1]["params"]["controller.max_speed_mps"].get<double>(), 0.8);
  EXPECT_EQ(merged["runs"][0]["summary"]["repeats"].size(), 1u);
  for (const auto& [id, dir] : RunDirs(out)) {
    EXPECT_EQ(Starts(dir), 1) << id;
    EXPECT_TRUE(fs::exists(dir / "repeat_0" / "frames.csv")) << id;
  }
  // The two speeds share one teach: one run taught it while the other waited, then loaded it.
  int loaded = 0;
  for (const auto& run : merged.at("runs")) {
    loaded += run["summary"]["teach"]["loaded"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(loaded, 1);
  int waited = 0;
  for (const auto& [id, dir] : RunDirs(out)) {
    waited += ReadFile(dir / "log.txt").find("waiting for the teach") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(waited, 1);
  const std::string teach_id =
      nlohmann::json::parse(ReadFile(out / "plan.json"))["runs"][0]["teach"];
  EXPECT_TRUE(fs::exists(out / "teaches" / teach_id / "teach.json")) << teach_id;
  EXPECT_EQ(std::distance(fs::directory_iterator(out / "teaches"), fs::directory_iterator()), 1);

  // A rerun finds every run finished and starts none.
  const Result again = RunCli("sweep " + file.string() + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("ran 0, skipped 2"), std::string::npos) << again.output;
  for (const auto& [id, dir] : RunDirs(out)) EXPECT_EQ(Starts(dir), 1) << id;

  // The report: tuning table and plot, the best setting named, the figures as PNG files.
  const Result report = RunCli("report " + out.string());
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const std::string html = ReadFile(out / "report.html");
  EXPECT_NE(html.find("id='tuning-table'"), std::string::npos);
  EXPECT_NE(html.find("id='best-setting'"), std::string::npos);
  EXPECT_NE(html.find("controller.max_speed_mps=0."), std::string::npos);
  for (const char* png : {"tuning.png", "inliers_0.png", "error_0.png", "map.png"}) {
    EXPECT_GT(fs::file_size(out / "report" / png), 5000u) << png;
  }
  const nlohmann::json tuning = nlohmann::json::parse(ReadFile(out / "report" / "tuning.json"));
  EXPECT_EQ(tuning.at("settings").size(), 2u);
  EXPECT_TRUE(tuning.at("best").contains("controller.max_speed_mps"));
}

/// A run's summary without what may differ between two runs of the same settings.
nlohmann::json WithoutWallTimes(nlohmann::json summary) {
  summary.erase("wall_s");
  summary.at("teach").erase("loaded");  // which of the runs sharing a teach taught it
  for (auto& repeat : summary.at("repeats")) repeat.erase("wall_s");
  return summary;
}

TEST(SweepCli, OneJobAndTwoJobsGiveTheSameSummaries) {
  const fs::path file = WriteSweep("jobs", "  controller.max_speed_mps: [0.6, 0.8]\n");
  const fs::path dir = file.parent_path();
  for (const char* jobs : {"1", "2"}) {
    const Result r =
        RunCli("sweep " + file.string() + " --out " + (dir / jobs).string() + " --jobs " + jobs);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const nlohmann::json one = nlohmann::json::parse(ReadFile(dir / "1" / "sweep.json"));
  const nlohmann::json two = nlohmann::json::parse(ReadFile(dir / "2" / "sweep.json"));
  ASSERT_EQ(one.at("runs").size(), 2u);
  ASSERT_EQ(two.at("runs").size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(one["runs"][i]["id"], two["runs"][i]["id"]);
    EXPECT_EQ(WithoutWallTimes(one["runs"][i]["summary"]),
              WithoutWallTimes(two["runs"][i]["summary"]))
        << i;
    const std::string id = one["runs"][i]["id"];
    EXPECT_EQ(ReadFile(dir / "1" / "runs" / id / "repeat_0" / "frames.csv"),
              ReadFile(dir / "2" / "runs" / id / "repeat_0" / "frames.csv"))
        << id;
  }
}

TEST(SweepCli, ARunOfAnotherTeachTakesTheSlotBeforeOneThatWouldWaitForATeach) {
  // Two teaches, two runs each, in file order A, A, B, B: the second slot goes to B's first run,
  // which teaches B, rather than to A's second, which would only wait for A's teach.
  const fs::path file = WriteSweep("teach_first",
                                   "  teach: [\"2021-08-03 12:00\", \"2021-08-03 16:00\"]\n"
                                   "  controller.max_speed_mps: [0.6, 0.8]\n");
  const fs::path out = file.parent_path() / "out";
  const Result r = RunCli("sweep " + file.string() + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ran 4, skipped 0"), std::string::npos) << r.output;

  const nlohmann::json plan = nlohmann::json::parse(ReadFile(out / "plan.json"));
  std::map<std::string, std::string> teach_of;
  for (const auto& run : plan.at("runs")) {
    teach_of[run.at("id").get<std::string>()] = run.at("teach").get<std::string>();
  }
  ASSERT_EQ(teach_of.size(), 4u);
  std::vector<std::string> started;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("started ", 0) == 0) started.push_back(line.substr(8, line.find(" (pid") - 8));
  }
  ASSERT_EQ(started.size(), 4u) << r.output;
  ASSERT_EQ(teach_of.count(started[0]) + teach_of.count(started[1]), 2u) << r.output;
  EXPECT_NE(teach_of.at(started[0]), teach_of.at(started[1])) << r.output;

  // Each teach taught once and loaded once.
  const nlohmann::json merged = nlohmann::json::parse(ReadFile(out / "sweep.json"));
  std::map<std::string, int> loaded;
  for (const auto& run : merged.at("runs")) {
    loaded[teach_of.at(run.at("id").get<std::string>())] +=
        run["summary"]["teach"]["loaded"].get<bool>() ? 1 : 0;
  }
  ASSERT_EQ(loaded.size(), 2u);
  for (const auto& [teach, count] : loaded) EXPECT_EQ(count, 1) << teach;
}

TEST(SweepCli, ShardsRunDisjointRunsAndTheLastOneMerges) {
  const fs::path file = WriteSweep("shards", "  seeds.repeats: [1, 2]\n");
  const fs::path out = file.parent_path() / "out";
  const Result first = RunCli("sweep " + file.string() + " --out " + out.string() + " --shard 0/2");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("ran 1, skipped 0"), std::string::npos) << first.output;
  EXPECT_FALSE(fs::exists(out / "sweep.json"));  // one run is still missing

  // --merge of an incomplete sweep lists what is missing.
  const Result partial = RunCli("sweep " + file.string() + " --out " + out.string() + " --merge");
  ASSERT_EQ(partial.exit_code, 0) << partial.output;
  EXPECT_NE(partial.output.find("merged 1 of 2 runs (incomplete)"), std::string::npos)
      << partial.output;
  EXPECT_EQ(nlohmann::json::parse(ReadFile(out / "sweep.json")).at("missing").size(), 1u);

  const Result second =
      RunCli("sweep " + file.string() + " --out " + out.string() + " --shard 1/2");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("ran 1, skipped 0"), std::string::npos) << second.output;
  const nlohmann::json merged = nlohmann::json::parse(ReadFile(out / "sweep.json"));
  EXPECT_TRUE(merged.at("complete").get<bool>());
  EXPECT_EQ(merged.at("runs").size(), 2u);
  for (const auto& [id, dir] : RunDirs(out)) {
    EXPECT_EQ(Starts(dir), 1) << id;
    const std::string attempts = ReadFile(dir / "attempts.log");
    EXPECT_NE(attempts.find("shard "), std::string::npos);
    // Each run's end carries its peak resident size (a vtrbench run with MuJoCo and EGL holds
    // well over 50 MB).
    const std::size_t rss = attempts.find("peak_rss_mb ");
    ASSERT_NE(rss, std::string::npos) << attempts;
    EXPECT_GT(std::stol(attempts.substr(rss + 12)), 50) << attempts;
  }
}

// A study run a few repeat times at a time into one output directory: --repeat runs only those
// times' runs, a later call the rest, and only then is the sweep merged.
TEST(SweepCli, RepeatRunsOnlyThoseRepeatTimesAndALaterCallTheRest) {
  const fs::path file = WriteSweep("repeat", "  seeds.repeats: [1]\n");
  std::ofstream(file, std::ios::app)
      << "split_repeats: true\nrepeats: {datetimes: [\"2021-08-03 12:00\", \"2021-08-03 "
         "19:00\"]}\n";
  const fs::path out = file.parent_path() / "out";
  const std::string sweep = "sweep " + file.string() + " --out " + out.string();
  // The repeats' labels (the time alone: the teach is of the same day).
  const auto finished_repeats = [&] {
    std::vector<std::string> labels;
    for (const auto& [id, dir] : RunDirs(out)) {
      if (!fs::exists(dir / "summary.json")) continue;
      const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir / "summary.json"));
      labels.push_back(summary.at("repeats").at(0).at("label").get<std::string>());
    }
    std::ranges::sort(labels);
    return labels;
  };

  const Result first = RunCli(sweep + " --repeat '2021-08-03 19:00'");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("ran 1, skipped 0 finished, failed 0 (this shard: 1 of 2 runs)"),
            std::string::npos)
      << first.output;
  EXPECT_EQ(finished_repeats(), std::vector<std::string>{"19:00"});
  EXPECT_FALSE(fs::exists(out / "sweep.json"));  // 12:00 is still missing

  // The whole sweep runs the one left and merges; both times again run nothing.
  const Result rest = RunCli(sweep);
  ASSERT_EQ(rest.exit_code, 0) << rest.output;
  EXPECT_NE(rest.output.find("ran 1, skipped 1 finished"), std::string::npos) << rest.output;
  EXPECT_EQ(finished_repeats(), (std::vector<std::string>{"12:00", "19:00"}));
  EXPECT_TRUE(nlohmann::json::parse(ReadFile(out / "sweep.json")).at("complete").get<bool>());
  const Result again = RunCli(sweep + " --repeat '2021-08-03 12:00' --repeat '2021-08-03 19:00'");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("ran 0, skipped 2 finished, failed 0 (this shard: 2 of 2 runs)"),
            std::string::npos)
      << again.output;
  for (const auto& [id, dir] : RunDirs(out)) EXPECT_EQ(Starts(dir), 1) << id;

  // A time the sweep does not repeat at, and --repeat where the repeats are not split: exit 2,
  // one line naming the time or the reason.
  const Result unknown = RunCli(sweep + " --repeat '2021-08-03 17:00'");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_EQ(std::count(unknown.output.begin(), unknown.output.end(), '\n'), 1) << unknown.output;
  EXPECT_NE(unknown.output.find("--repeat: '2021-08-03 17:00' is not a repeat time"),
            std::string::npos)
      << unknown.output;
  const fs::path whole = WriteSweep("repeat_whole", "  seeds.repeats: [1]\n");
  const Result not_split =
      RunCli("sweep " + whole.string() + " --out " + (whole.parent_path() / "out").string() +
             " --repeat '2021-08-03 12:00'");
  EXPECT_EQ(not_split.exit_code, 2) << not_split.output;
  EXPECT_NE(not_split.output.find("split_repeats"), std::string::npos) << not_split.output;
  EXPECT_FALSE(fs::exists(whole.parent_path() / "out"));  // nothing written
}

TEST(SweepCli, BadSweepIsExitTwoWithOneLineNamingFileLineAndField) {
  const fs::path file = WriteSweep("bad", "  controller.max_speed_mps: [0.5, 7]\n");
  const Result r =
      RunCli("sweep " + file.string() + " --out " + (file.parent_path() / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(r.output.rfind("error: " + file.string() + ":4:", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("max_speed_mps"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(file.parent_path() / "out"));  // nothing written
  const fs::path good = WriteSweep("bad_shard", "  seeds.repeats: [1]\n");
  const Result shard = RunCli("sweep " + good.string() + " --out " +
                              (good.parent_path() / "out").string() + " --shard 2/2");
  EXPECT_EQ(shard.exit_code, 2) << shard.output;
  EXPECT_NE(shard.output.find("--shard: '2/2'"), std::string::npos) << shard.output;
}

TEST(SweepCli, ReportOfADirectoryWithoutResultsIsExitTwo) {
  const fs::path dir = vtrb::testing::FreshDir("sweep_cli_empty");
  const Result r = RunCli("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find(dir.string()), std::string::npos) << r.output;
}

// A relative --out (the runs of a sweep given one, and `run` itself): the generated world's
// texture files must still be found (they were not, before the world directory was made absolute).
TEST(SweepCli, RelativeOutputDirectoriesWork) {
  const fs::path file = WriteSweep("relative", "  seeds.repeats: [1]\n");
  const Result run = RunCli("run " + (file.parent_path() / "tiny.yaml").string() + " --out " +
                            fs::relative(file.parent_path() / "run_out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(file.parent_path() / "run_out" / "summary.json"));
  const Result render = RunCli("render --scene proving_ground --time 12:00 --at 2 --out " +
                               fs::relative(file.parent_path() / "render_out").string());
  ASSERT_EQ(render.exit_code, 0) << render.output;
}

// Kills a sweep (SIGKILL) once its first run has finished, while the next is running, then
// restarts it: every run finishes, the runs finished before the kill are kept byte for byte and
// started once, and only the run cut off by the kill starts twice.
TEST(SweepCli, KilledSweepRestartsKeepingFinishedRunsAndRunningNoneTwice) {
  const fs::path file = WriteSweep("kill", "  seeds.repeats: [1, 2, 3]\n");
  const fs::path out = file.parent_path() / "out";

  // Start the sweep in the background.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (file.parent_path() / "first.log").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(VTRB_CLI_PATH, VTRB_CLI_PATH, "sweep", file.c_str(), "--out", out.c_str(), "--jobs",
            "1", nullptr);
    ::_exit(127);
  }

  // Wait for the first finished run, then kill the sweep.
  std::map<std::string, std::string> finished;  // id -> summary.json bytes
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (finished.empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (const auto& [id, dir] : RunDirs(out)) {
      if (fs::exists(dir / "summary.json")) finished[id] = ReadFile(dir / "summary.json");
    }
  }
  ASSERT_FALSE(finished.empty()) << ReadFile(file.parent_path() / "first.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the next run start
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  for (const auto& [id, dir] : RunDirs(out)) {
    if (fs::exists(dir / "summary.json")) finished[id] = ReadFile(dir / "summary.json");
  }
  ASSERT_LT(finished.size(), 3u) << "the sweep ended before the kill";

  // The run the kill cut off died with the sweep (its process is gone or a zombie).
  for (const auto& [id, dir] : RunDirs(out)) {
    if (finished.contains(id) || !fs::exists(dir / "attempts.log")) continue;
    const std::string attempts = ReadFile(dir / "attempts.log");
    const int child = std::stoi(attempts.substr(attempts.rfind(" pid ") + 5));
    bool gone = false;
    for (int i = 0; i < 50 && !gone; ++i) {
      const std::string stat = ReadFile("/proc/" + std::to_string(child) + "/stat");
      gone = stat.empty() || stat.find(") Z ") != std::string::npos;
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_TRUE(gone) << "run " << id << " (pid " << child << ") outlived the killed sweep";
  }

  // Restart it: the rest runs, the finished runs are skipped.
  const Result r = RunCli("sweep " + file.string() + " --out " + out.string() + " --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("skipped " + std::to_string(finished.size()) + " finished"),
            std::string::npos)
      << r.output;
  int starts = 0;
  for (const auto& [id, dir] : RunDirs(out)) {
    ASSERT_TRUE(fs::exists(dir / "summary.json")) << id;
    starts += Starts(dir);
    if (finished.contains(id)) {
      EXPECT_EQ(Starts(dir), 1) << id;
      EXPECT_EQ(ReadFile(dir / "summary.json"), finished[id]) << id;
    } else {
      EXPECT_LE(Starts(dir), 2) << id;
    }
  }
  EXPECT_LE(starts, 4);  // 3 runs, at most one cut off by the kill
  EXPECT_TRUE(nlohmann::json::parse(ReadFile(out / "sweep.json")).at("complete").get<bool>());
}

}  // namespace
