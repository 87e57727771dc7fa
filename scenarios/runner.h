#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "scenarios/scenario.h"

namespace vtrb::scenarios {

/// Options of one run that are not part of the scenario.
struct RunOptions {
  std::filesystem::path out;
  /// Hands the controller the ground-truth pose instead of the navigator's estimate (a test mode
  /// that isolates the controller; localization still runs and is counted).
  bool oracle = false;
  /// A teach folder, which runs of the same teach settings (TeachSettingsYaml) can share: a run
  /// loads the teach saved there, or teaches and saves it there when it has none. The folder is
  /// locked meanwhile (flock), so that runs started together teach once. A teach that fails is
  /// recorded there (teach_failed.json), and the runs sharing it then fail at once with its error.
  /// Empty: the run's own folder, `out`/teach, which only a rerun into the same `out` loads.
  std::filesystem::path teach_dir;
  /// Called with a progress fraction in [0, 1] and a short status (for a progress bar).
  std::function<void(double, const std::string&)> progress;
};

/// The settings a teach depends on: the scenario as YAML with the fields only repeats read
/// (repeats, controller, localization inliers, the prior check, corridor, start offsets and their
/// seed, images, expectations) at their defaults, plus a world file's contents and a learned
/// model's hash. Two scenarios with the same text teach the same map.
std::string TeachSettingsYaml(const Scenario& scenario);

/// Runs a scenario in lock step: teaches the route once with the scripted driver (building and
/// saving the map; or loads the teach from `options.teach_dir`), then drives every repeat
/// autonomously from the route's start (with a small seeded lateral offset) on the navigator's
/// estimate. Writes into `options.out`: scenario.yaml (the effective config), map.vtrbmap,
/// summary.json and per repeat a folder with frames.csv, estimated and ground-truth trajectories
/// (TUM format) and a few left camera images; the tables are streamed as FILE.partial while a
/// repeat runs and renamed when it ends (StreamedFile), and the summary of the repeats finished so
/// far is rewritten as summary.json.partial after each one (removed once summary.json is written,
/// after the last). A rerun of the same scenario into the same `out` after a kill loads the teach
/// from `out`/teach (unless `teach_dir` is given) and keeps the repeats that summary.json.partial
/// holds, driving only the others: the summary is the one an uninterrupted run gives, but for wall
/// times and `teach.loaded`. When the scenario sets expectations, summary.json holds their checks
/// ("expectations", ChecksJson). Returns the summary. Throws
/// vtrb::InputError on bad input (world, features, a teach folder that is unreadable or holds
/// another teach) before writing results.
nlohmann::json RunScenario(const Scenario& scenario, const RunOptions& options);

}  // namespace vtrb::scenarios
