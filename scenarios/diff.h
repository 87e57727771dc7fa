#pragma once
// `vtrbench diff`: a run's (or sweep's) results against a baseline's, per repeat and metric, with
// the tolerances of the scenario's `expectations.regression` or of the command line.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "scenarios/expectations.h"

namespace vtrb::scenarios {

/// One metric of one repeat, compared.
struct DiffRow {
  std::string repeat;  ///< the repeat's label (a sweep's: "RUN_ID/LABEL")
  std::string metric;
  double base = 0.0;
  double now = 0.0;
  /// How much worse `now` is than `base` in the metric's direction (< 0: better).
  double worsening = 0.0;
  Tolerance tolerance;
  bool regression = false;  ///< worse by more than the tolerance allows
};

/// What a diff found.
struct DiffResult {
  std::vector<DiffRow> rows;
  std::vector<std::string> missing;  ///< repeats of the baseline that the new results lack
  std::vector<std::string> added;    ///< repeats only the new results have
  int regressions = 0;               ///< rows that regressed, plus missing repeats
};

/// Compares the results in `base_dir` and `new_dir`, each the output folder of `vtrbench run`
/// (summary.json) or of `vtrbench sweep` (sweep.json). Tolerances per metric: those of the
/// baseline's scenario (expectations.regression), overridden by `overrides`; a metric with none
/// must not worsen at all. Files of a newer format version than this build's are input errors.
/// Throws vtrb::InputError when a folder holds neither file or one is unreadable, or when the two
/// are of different kinds.
DiffResult DiffResults(const std::filesystem::path& base_dir, const std::filesystem::path& new_dir,
                       const std::map<std::string, Tolerance>& overrides);

/// Parses a command-line tolerance "METRIC=VALUE" (absolute, in the metric's unit) or
/// "METRIC=VALUE%" (relative to the baseline). Throws vtrb::InputError naming `option`.
std::pair<std::string, Tolerance> ParseTolerance(const std::string& text,
                                                 const std::string& option = "--tolerance");

/// The diff as a table: per repeat and metric the baseline, the new value, the change, the
/// tolerance and the verdict (same, better, worse, REGRESSION), then the missing repeats and a
/// last line with the count of regressions.
std::string DiffTable(const DiffResult& diff);

}  // namespace vtrb::scenarios
