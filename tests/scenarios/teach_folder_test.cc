#include "scenarios/teach_folder.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "robot/util/input_error.h"
#include "tests/fresh_dir.h"

namespace vtrb::scenarios {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  return vtrb::testing::FreshDir("teach_folder_" + name);
}

/// The message `f` throws as E; fails the test when it throws nothing or another type.
template <typename E, typename F>
std::string MessageOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "threw nothing";
  return "";
}

TEST(TeachLock, ASecondHolderWaitsUntilTheFirstLetsGo) {
  const auto dir = TempDir("lock") / "teach";
  std::optional<TeachLock> first;
  int first_waits = 0;
  first.emplace(dir, [&] { ++first_waits; });  // creates the folder
  EXPECT_EQ(first_waits, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "lock"));

  std::atomic<bool> waited = false;
  std::atomic<bool> locked = false;
  std::thread second([&] {
    const TeachLock lock(dir, [&] { waited = true; });
    locked = true;
  });
  // flock locks belong to open files, so a second lock in this process waits as another
  // process's would.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!waited && !locked && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(waited);
  EXPECT_FALSE(locked);
  first.reset();
  second.join();
  EXPECT_TRUE(locked);

  int waits = 0;
  const TeachLock free_again(dir, [&] { ++waits; });
  EXPECT_EQ(waits, 0);
}

TEST(FailedTeach, ARecordStopsLaterRunsOfTheSameSettingsWithItsError) {
  const auto dir = TempDir("failed");
  const std::string settings = "world: campus\nteach: \"2021-08-03 12:00\"\n";
  ThrowIfTeachFailed(dir, settings);  // none recorded: nothing to say

  RecordFailedTeach(dir, settings, "teach did not reach the route's end");
  EXPECT_EQ(FailedTeachFile(dir), dir / "teach_failed.json");
  EXPECT_EQ(SavedTeachFile(dir), dir / "teach.json");
  const std::string same =
      MessageOf<std::runtime_error>([&] { ThrowIfTeachFailed(dir, settings); });
  EXPECT_EQ(same, (dir / "teach_failed.json").string() +
                      ": this teach failed in an earlier run (teach did not reach the route's "
                      "end); delete the file to teach again");

  // Of other settings: the folder belongs to another teach (an input error, as for teach.json).
  const std::string other =
      MessageOf<InputError>([&] { ThrowIfTeachFailed(dir, "world: campus\n"); });
  EXPECT_NE(other.find("teach_failed.json: records the failed teach of other settings"),
            std::string::npos)
      << other;

  // Damaged: an input error naming the file.
  std::ofstream(dir / "teach_failed.json") << "{\"format\": \"vtrbench fail";
  const std::string damaged = MessageOf<InputError>([&] { ThrowIfTeachFailed(dir, settings); });
  EXPECT_NE(damaged.find("teach_failed.json: not a vtrbench failed-teach record"),
            std::string::npos)
      << damaged;

  // Deleted, as the message says: teaching may go on.
  std::filesystem::remove(dir / "teach_failed.json");
  ThrowIfTeachFailed(dir, settings);
}

}  // namespace
}  // namespace vtrb::scenarios
