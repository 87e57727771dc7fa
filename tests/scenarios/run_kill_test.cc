// `vtrbench run` killed with SIGKILL at seeded random points, inside the teach and among the
// repeats, then run again: the run completes with the summary an uninterrupted run gives, keeps
// the repeats it had finished (they are not driven twice) and leaves no temporary file.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace {

namespace fs = std::filesystem;
using vtrb::testing::ReadFile;

/// Starts `vtrbench run SCENARIO --out OUT` in a child process; returns its pid.
pid_t StartRun(const fs::path& scenario, const fs::path& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::unsetenv("DISPLAY");
    ::execl(VTRB_CLI_PATH, VTRB_CLI_PATH, "run", scenario.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Waits until `ready` holds (polling every 20 ms; at most 300 s), then `delay_s` more, and kills
/// the run with SIGKILL. Returns whether the run was still going when it was killed.
template <typename Ready>
bool KillWhen(pid_t pid, Ready ready, double delay_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!ready() && std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return false;  // ended before
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  const bool alive = ::waitpid(pid, nullptr, WNOHANG) == 0;
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return alive;
}

/// A summary without what may differ between an interrupted and an uninterrupted run.
nlohmann::json Comparable(nlohmann::json summary) {
  summary.erase("wall_s");
  summary.at("teach").erase("loaded");
  for (auto& repeat : summary.at("repeats")) repeat.erase("wall_s");
  return summary;
}

/// Files under `dir` that a writer left half-done.
std::vector<std::string> Leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos || name.ends_with(".partial")) {
      found.push_back(entry.path().string());
    }
  }
  return found;
}

TEST(RunKill, KilledInTheTeachAndAmongTheRepeatsARerunFinishesAsIfUninterrupted) {
  const fs::path dir = vtrb::testing::FreshDir("run_kill");
  std::ofstream(dir / "three.yaml")
      << "name: three\nworld: campus\nteach: \"2021-08-03 12:00\"\n"
         "repeats: {datetimes: [\"2021-08-03 12:00\", \"2021-08-03 12:30\", \"2021-08-03 "
         "13:00\"]}\n"
         "route: {from_m: 0, length_m: 6}\nfeatures: orb\nimages_per_repeat: 1\n";
  const fs::path scenario = dir / "three.yaml";

  // The uninterrupted run.
  const vtrb::testing::Result reference =
      vtrb::testing::RunCli("run " + scenario.string() + " --out " + (dir / "reference").string());
  ASSERT_EQ(reference.exit_code, 0) << reference.output;

  // Killed while it teaches: after it wrote its scenario, before the teach is saved.
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> delay(0.0, 1.0);
  const fs::path out = dir / "killed";
  const fs::path saved_teach = out / "teach" / "teach.json";
  ASSERT_TRUE(KillWhen(
      StartRun(scenario, out), [&] { return fs::exists(out / "scenario.yaml"); }, delay(rng)));
  EXPECT_FALSE(fs::exists(saved_teach)) << "the kill came after the teach";
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  // Again, killed among the repeats: once the first is finished (and recorded), a little later.
  ASSERT_TRUE(KillWhen(
      StartRun(scenario, out), [&] { return fs::exists(out / "summary.json.partial"); },
      2.0 * delay(rng)));
  ASSERT_TRUE(fs::exists(saved_teach));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  struct stat first {};
  ASSERT_EQ(::stat((out / "repeat_0" / "frames.csv").c_str(), &first), 0);

  // The rerun finishes: the same summary and tables, the finished repeat kept as it was.
  const vtrb::testing::Result rerun =
      vtrb::testing::RunCli("run " + scenario.string() + " --out " + out.string());
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("the teach was loaded from " + (out / "teach").string()),
            std::string::npos)
      << rerun.output;
  const auto read = [](const fs::path& file) {
    return nlohmann::json::parse(ReadFile(file), nullptr, false);
  };
  EXPECT_EQ(Comparable(read(out / "summary.json")),
            Comparable(read(dir / "reference" / "summary.json")));
  for (const char* repeat : {"repeat_0", "repeat_1", "repeat_2"}) {
    EXPECT_EQ(ReadFile(out / repeat / "frames.csv"),
              ReadFile(dir / "reference" / repeat / "frames.csv"))
        << repeat;
  }
  struct stat after {};
  ASSERT_EQ(::stat((out / "repeat_0" / "frames.csv").c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, first.st_ino) << "the finished repeat was driven again";
  EXPECT_EQ(after.st_mtim.tv_nsec, first.st_mtim.tv_nsec);
  EXPECT_TRUE(Leftovers(out).empty()) << Leftovers(out).front();
}

}  // namespace
