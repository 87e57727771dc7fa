#pragma once
// Sweeps: a base scenario expanded over grids of its fields into runs; the runs go in parallel
// child processes and in shards, finished runs are skipped, and all runs merge into one sweep.json.
//
// A run is one teach plus its repeats (one `vtrbench run`). With `split_repeats`, every repeat
// time becomes a run of its own, so that the repeats of one study spread over jobs and shards.
// Runs of the same teach settings share one teach (out/teaches/<teach id>): the first to need it
// teaches, the others wait for it and load it.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenarios/expectations.h"

namespace vtrb::scenarios {

/// One run of a sweep: a generated scenario, named by its parameters.
struct SweepRun {
  /// Readable parameter values plus 8 hex digits of a hash of the generated scenario text: the
  /// same sweep file gives the same ids on every load, shard count and machine.
  std::string id;
  nlohmann::json params;      ///< grid field -> value, plus "repeat" -> date-time when split
  std::string scenario_yaml;  ///< the generated scenario (runs/<id>/run.yaml)
  /// "teach-" plus 8 hex digits of a hash of the run's TeachSettingsYaml: runs with the same
  /// teach id teach the same map.
  std::string teach_id;
  /// The grid point it belongs to (its parameters but the repeat, as in the id); the runs of one
  /// point make one group.
  std::string group;
  /// The bounds the run is checked against (a split run's: those that select its repeat).
  Expectations expectations;
};

/// A sweep file, expanded (scenarios/sweep_*.yaml, tune_controller.yaml).
struct Sweep {
  std::string name;
  std::string file;                    ///< the sweep file, for messages
  std::vector<std::string> grid_keys;  ///< dotted scenario fields, in file order
  bool split_repeats = false;
  bool share_teach = true;     ///< runs of one teach id share out/teaches/<teach id>
  std::vector<SweepRun> runs;  ///< the grid's product in file order (first key outermost)
  /// With split_repeats, a run holds one repeat, so the bounds over all repeats (expectations'
  /// `overall`) and the check that each per-repeat bound selects some repeat are made over each
  /// group's repeats once all of them are finished: group -> the point's expectations (only
  /// groups that set some).
  std::map<std::string, Expectations> group_expectations;
};

/// Reads and expands a sweep. Every generated scenario is validated; unknown keys, wrong types and
/// out-of-range values throw vtrb::InputError with file:line:col and the field.
Sweep LoadSweep(const std::filesystem::path& file);

/// Shard `index` of `count` (0-based: index in [0, count)) takes the runs i with i % count ==
/// index.
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses "I/N" (0 <= I < N). Throws vtrb::InputError naming `option`.
Shard ParseShard(const std::string& text, const std::string& option = "--shard");

/// Whether run `run_index` belongs to `shard`.
bool InShard(std::size_t run_index, const Shard& shard);

/// How to run a sweep.
struct SweepOptions {
  std::filesystem::path out;
  int jobs = 1;  ///< runs at a time, each in its own process
  Shard shard;
  /// Only the runs of these repeat times (each as written in the sweep's repeats, e.g. "2021-08-03
  /// 20:51"), within the shard; empty: every repeat time. Only for sweeps that split their
  /// repeats; a time the sweep does not repeat at is an error. The other runs are left for a later
  /// call, so a study can be run a few repeats at a time into one output directory.
  std::vector<std::string> repeats;
  /// The vtrbench executable whose `run` subcommand runs one run (usually /proc/self/exe).
  std::filesystem::path executable;
  /// One line per event (run started, finished, failed); may be empty.
  std::function<void(const std::string&)> log;
};

/// What a sweep call did.
struct SweepResult {
  int runs = 0;                     ///< in the whole sweep
  int in_shard = 0;                 ///< in this shard (and of the chosen repeat times)
  int already_finished = 0;         ///< in this shard, finished before this call (skipped)
  int ran = 0;                      ///< finished by this call
  int busy = 0;                     ///< locked by another live process (skipped)
  std::vector<std::string> failed;  ///< ids whose process failed (see runs/<id>/log.txt)
  bool merged = false;              ///< every run of the sweep was finished: sweep.json written
};

/// Runs the shard's unfinished runs, `jobs` at a time, each as `executable run run.yaml --out
/// runs/<id>` (plus `--teach teaches/<teach id>` when the sweep shares teaches) with its output in
/// runs/<id>/log.txt. A run is finished when runs/<id>/summary.json exists (the runner writes it
/// atomically, last); a run directory is locked (flock) while its process lives, so a restarted or
/// overlapping sweep never runs a run twice at once, and each start appends a line to
/// runs/<id>/attempts.log. Runs start in file order, except that a run whose teach another child
/// is still teaching yields its slot to a later run of another (or a saved) teach, and takes it
/// only when no such run is queued. Children die with the sweep (PDEATHSIG). Writes
/// out/plan.json (every run's id and parameters) and, when all runs are finished, out/sweep.json.
SweepResult RunSweep(const Sweep& sweep, const SweepOptions& options);

/// The sweep's results so far: its name, grid keys, `complete`, the ids of `missing` runs, per run
/// its id, parameters and summary (null while missing), and, when any run or group sets
/// expectations, "expectations": {"passed", "failed_runs": ids of runs that failed one,
/// "groups": [{"group", "passed", "checks"}] for the bounds over a finished group's repeats}. A
/// finished run's checks are made anew from the sweep file's bounds (its summary.json keeps the
/// ones it ran with); a group's are made by the call that finds all of its runs finished, so
/// with shards finishing together only `sweep --merge` is sure to make them.
nlohmann::json CollectSweep(const Sweep& sweep, const std::filesystem::path& out);

/// Writes CollectSweep's result as out/sweep.json. Returns it.
nlohmann::json MergeSweep(const Sweep& sweep, const std::filesystem::path& out);

}  // namespace vtrb::scenarios
