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

/// A teach of three keyframes 1 m apart with no features, and its ground truth.
Taught ThreeKeyframes() {
  Taught taught;
  Pose3 step = Pose3::Identity();
  step.translation().x() = 1.0;
  for (int i = 0; i < 3; ++i) {
    taught.map.AddKeyframe(localization::PoseGraph::kTeachRun, i * 100'000'000LL, {}, step);
    Pose3 T = Pose3::Identity();
    T.translation() = Eigen::Vector3d(10.0 + i, -2.5, 0.125);
    taught.T_world_vertex.push_back(T);
  }
  taught.T_world_map = taught.T_world_vertex.front();
  taught.path_gt = {{10.0, -2.5}, {11.0 / 3.0, 0.1}, {12.0, -2.5}};
  taught.distance_m = 2.0000000000000004;
  taught.keyframes = 3;
  return taught;
}

TEST(TaughtFile, ReadsBackWhatWasSavedAndRefusesOtherSettings) {
  const auto dir = TempDir("taught");
  std::filesystem::create_directories(dir);
  EXPECT_FALSE(LoadTaught("a: 1\n", dir).has_value());  // nothing saved yet

  const Taught saved = ThreeKeyframes();
  SaveTaught(saved, "a: 1\nb: 2\n", dir);
  const std::optional<Taught> loaded = LoadTaught("a: 1\nb: 2\n", dir);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(loaded->map == saved.map);
  EXPECT_EQ(loaded->path_gt, saved.path_gt);  // doubles exactly
  EXPECT_EQ(loaded->distance_m, saved.distance_m);
  EXPECT_EQ(loaded->keyframes, 3);
  ASSERT_EQ(loaded->T_world_vertex.size(), 3u);
  EXPECT_TRUE(loaded->T_world_vertex[2].matrix() == saved.T_world_vertex[2].matrix());
  EXPECT_TRUE(loaded->T_world_map.matrix() == saved.T_world_map.matrix());

  // Other settings: refused, naming the file and the first line that differs.
  const std::string other = MessageOf<InputError>([&] { LoadTaught("a: 1\nb: 3\n", dir); });
  EXPECT_NE(other.find("teach.json: holds the teach of other settings ('b: 3' here, 'b: 2' "
                       "there)"),
            std::string::npos)
      << other;

  // A map that lost a keyframe no longer matches the ground truth.
  Taught short_map = saved;
  short_map.map = localization::PoseGraph();
  short_map.map.AddKeyframe(localization::PoseGraph::kTeachRun, 0, {}, Pose3::Identity());
  SaveTaught(short_map, "a: 1\n", dir);
  const std::string mismatch = MessageOf<InputError>([&] { LoadTaught("a: 1\n", dir); });
  EXPECT_NE(mismatch.find("its keyframes do not match"), std::string::npos) << mismatch;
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
