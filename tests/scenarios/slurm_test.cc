// The Slurm scripts against a real single-node Slurm (label `slurm`): starts munge, slurmctld and
// slurmd on localhost (tools/slurm/local_cluster.sh), submits a two-shard sweep of tiny runs with
// tools/slurm/submit_sweep.sh (a job array and a dependent merge job) and checks the merged
// sweep.json and the report. Skips unless root with Debian's slurm-wlm and munge installed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace {

using vtrb::testing::ReadFile;
using vtrb::testing::Result;

/// A command's output and errors together.
Result Shell(const std::string& command) { return vtrb::testing::Shell(command + " 2>&1"); }

namespace fs = std::filesystem;

/// The job's state from `scontrol show job` ("COMPLETED", "PENDING", ...), or "" when unknown.
std::string JobState(const std::string& id) {
  const Result r = Shell("scontrol show job " + id);
  const auto at = r.output.find("JobState=");
  if (at == std::string::npos) return "";
  return r.output.substr(at + 9, r.output.find(' ', at) - at - 9);
}

TEST(Slurm, JobArrayRunsTheShardsAndTheDependentJobMergesThem) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to start slurmctld, slurmd and munged";
  if (!fs::exists("/usr/sbin/slurmctld") || !fs::exists("/usr/sbin/slurmd") ||
      !fs::exists("/usr/sbin/munged") || !fs::exists("/usr/bin/sbatch")) {
    GTEST_SKIP() << "slurm-wlm and munge are not installed (apt-get install slurm-wlm munge)";
  }
  const fs::path tools = fs::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "tools" / "slurm";
  const Result cluster = Shell("bash " + (tools / "local_cluster.sh").string() + " start");
  ASSERT_EQ(cluster.exit_code, 0) << cluster.output;

  // A sweep of two tiny runs, one per shard.
  const fs::path dir = vtrb::testing::FreshDir("slurm");
  std::ofstream(dir / "tiny.yaml") << R"(name: tiny
world: proving_ground
teach: "2021-08-03 12:00"
repeats: {datetimes: ["2021-08-03 12:00"]}
route: {from_m: 0, length_m: 3}
camera_rate_hz: 5
images_per_repeat: 1
)";
  std::ofstream(dir / "sweep.yaml")
      << "name: slurm_tiny\nscenario: tiny.yaml\ngrid:\n  seeds.repeats: [1, 2]\n";
  const fs::path out = dir / "out";
  const Result submit = Shell(std::string("env VTRB_CLI=") + VTRB_CLI_PATH + " bash " +
                              (tools / "submit_sweep.sh").string() + " " +
                              (dir / "sweep.yaml").string() + " " + out.string() + " 2 1");
  ASSERT_EQ(submit.exit_code, 0) << submit.output;
  std::istringstream ids(submit.output);
  std::string array_id;
  std::string merge_id;
  ASSERT_TRUE(ids >> array_id >> merge_id) << submit.output;

  // Wait for the merge job.
  std::string state;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (std::chrono::steady_clock::now() < deadline) {
    state = JobState(merge_id);
    if (state == "COMPLETED" || state == "FAILED" || state == "CANCELLED" || state == "TIMEOUT" ||
        (state.empty() && fs::exists(out / "report.html"))) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  ASSERT_TRUE(state == "COMPLETED" || state.empty())
      << "merge job " << merge_id << ": " << state << "\n"
      << ReadFile(out / "slurm" / "merge.out") << ReadFile(out / "slurm" / "shard-0.out")
      << ReadFile(out / "slurm" / "shard-1.out");

  // One merged summary of both runs, each run by its own shard, and the report.
  const nlohmann::json merged = nlohmann::json::parse(ReadFile(out / "sweep.json"));
  EXPECT_TRUE(merged.at("complete").get<bool>());
  ASSERT_EQ(merged.at("runs").size(), 2u);
  std::set<std::string> shards;
  for (const auto& run : merged.at("runs")) {
    EXPECT_EQ(run.at("summary").at("repeats").size(), 1u);
    const std::string attempts =
        ReadFile(out / "runs" / run.at("id").get<std::string>() / "attempts.log");
    EXPECT_EQ(std::count(attempts.begin(), attempts.end(), '\n'), 2) << attempts;  // start, end
    shards.insert(attempts.substr(attempts.find("shard "), 9));
  }
  EXPECT_EQ(shards, (std::set<std::string>{"shard 0/2", "shard 1/2"}));
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_NE(ReadFile(out / "slurm" / "shard-1.out").find("shard 1/2"), std::string::npos);
}

}  // namespace
