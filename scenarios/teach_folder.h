#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "localization/map/pose_graph.h"
#include "robot/pose.h"

namespace vtrb::scenarios {

/// An exclusive lock (flock) on a teach folder, held while a run teaches into it, so that runs
/// sharing the folder teach once: the others wait, then load. Creates the folder. The lock goes
/// with the process, so a killed run leaves none behind.
class TeachLock {
 public:
  /// Calls `on_wait` once before it waits for another holder.
  TeachLock(const std::filesystem::path& dir, const std::function<void()>& on_wait);
  ~TeachLock();
  TeachLock(const TeachLock&) = delete;
  TeachLock& operator=(const TeachLock&) = delete;

 private:
  int fd_ = -1;
};

/// teach.json's "version". Version 3 keys a teach by the whole scenario, as the config archive
/// writes it (config::Write: every field, block mappings), with the fields only repeats read at
/// their defaults; version 2 by the hand-written scenario text, version 1 without the prior check.
inline constexpr int kTeachFileVersion = 3;

/// The file of a teach folder written last, atomically: the teach's settings and ground truth. A
/// folder holds a complete teach exactly when it exists.
std::filesystem::path SavedTeachFile(const std::filesystem::path& dir);

/// The file that records a failed teach in a teach folder.
std::filesystem::path FailedTeachFile(const std::filesystem::path& dir);

/// Records in `dir` that the teach of `settings` failed with `error`, so that the runs waiting for
/// it, and later ones, fail at once instead of each driving the same failing teach again. Written
/// atomically; a run that is killed records nothing, and the next one teaches.
void RecordFailedTeach(const std::filesystem::path& dir, const std::string& settings,
                       const std::string& error);

/// Throws when `dir` records a failed teach: std::runtime_error naming the file and the teach's
/// error when it was of `settings` (delete the file to teach again), vtrb::InputError when it was
/// of other settings or the file is damaged. Does nothing when there is none.
void ThrowIfTeachFailed(const std::filesystem::path& dir, const std::string& settings);

/// What a teach leaves for the repeats: the map and the ground truth to score them against.
struct Taught {
  localization::PoseGraph map;
  std::vector<Eigen::Vector2d> path_gt;   ///< ground-truth teach path, world x, y every 5 cm
  Pose3 T_world_map = Pose3::Identity();  ///< ground truth of the first keyframe
  std::vector<Pose3> T_world_vertex;      ///< ground truth of the keyframes (the map's vertices)
  double distance_m = 0.0;                ///< driven, on ground truth
  int keyframes = 0;
};

/// Saves a teach into `dir`: the map, then teach.json (the teach's settings and its ground truth;
/// JSON numbers round-trip doubles exactly), each atomically; teach.json's presence marks a
/// complete teach.
void SaveTaught(const Taught& taught, const std::string& settings,
                const std::filesystem::path& dir);

/// The teach saved in `dir` when it has one. Throws vtrb::InputError naming the file when it is
/// unreadable, damaged, of another version, or holds the teach of other settings than `settings`.
std::optional<Taught> LoadTaught(const std::string& settings, const std::filesystem::path& dir);

}  // namespace vtrb::scenarios
