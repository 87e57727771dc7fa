#pragma once
// Expectations: bounds on a run's outcomes, set in the scenario YAML and checked after the run, so
// that CI can turn a result into pass or fail (exit 3 when one fails), and the tolerances with
// which `vtrbench diff` compares a run against a baseline.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/yaml_reader.h"

namespace vtrb::scenarios {

/// Which repeats an expectation covers: those whose label is listed (when labels are given) and
/// whose local time of day lies in [from, to] (when a range is given: "HH:MM"; a range with
/// from > to wraps past midnight, "21:00" to "04:00" is the night). Empty: every repeat.
struct RepeatSelector {
  std::vector<std::string> labels;
  std::string from;  ///< "HH:MM", with `to`; empty: no time range
  std::string to;

  bool operator==(const RepeatSelector&) const = default;

  /// Whether the repeat of this label and local date-time ("YYYY-MM-DDTHH:MM" as summary.json
  /// writes it) is covered.
  bool Selects(const std::string& label, const std::string& datetime) const;
};

/// Bounds on each selected repeat; an unset bound is not checked.
struct RepeatExpectation {
  std::string name;  ///< names it in the outputs ("night", "every repeat")
  RepeatSelector select;
  std::optional<bool> autonomous;
  std::optional<double> max_rmse_m;
  std::optional<double> max_error_m;
  /// Localization failures over attempts (a repeat without attempts has rate 1).
  std::optional<double> max_failure_rate;
  std::optional<double> max_vo_distance_during_failures_m;
  std::optional<double> min_median_inliers;
  std::optional<double> max_wall_s;  ///< wall time depends on the machine: off unless set

  bool operator==(const RepeatExpectation&) const = default;
};

/// Bounds over all the repeats of a run (of a sweep's group of runs, when it splits repeats).
struct OverallExpectation {
  std::optional<double> max_mean_rmse_m;
  std::optional<double> max_failure_rate;  ///< all failures over all attempts (none: 1)
  std::optional<int> min_autonomous;       ///< repeats that were autonomous

  bool empty() const { return !max_mean_rmse_m && !max_failure_rate && !min_autonomous; }
  bool operator==(const OverallExpectation&) const = default;
};

/// How much a metric may worsen against a baseline before `vtrbench diff` calls it a regression:
/// `absolute` in the metric's unit, or `relative` as a fraction of the baseline's value.
struct Tolerance {
  double absolute = 0.0;
  double relative = 0.0;
  bool is_relative = false;

  /// The allowed worsening from `base`.
  double AllowedFrom(double base) const;
  /// "abs 0.01" or "rel 10%".
  std::string Text() const;
  bool operator==(const Tolerance&) const = default;
};

/// A scenario's `expectations:` mapping.
struct Expectations {
  std::vector<RepeatExpectation> repeats;
  OverallExpectation overall;
  std::map<std::string, Tolerance> regression;  ///< metric name -> tolerance (DiffMetrics())

  /// No bound to check (tolerances alone check nothing after a run).
  bool empty() const { return repeats.empty() && overall.empty(); }
  bool operator==(const Expectations&) const = default;
};

/// Reads an `expectations:` mapping; wrong keys, types and ranges are vtrb::InputError with
/// file:line:col and the field.
Expectations ReadExpectations(yaml::MapReader& map);

/// The mapping as YAML text, indented by `indent` spaces, one key per line ("" when `e` is empty
/// and has no tolerances), such that ReadExpectations reads it back.
std::string ExpectationsYaml(const Expectations& e, int indent);

/// One checked bound.
struct Check {
  std::string name;    ///< the expectation's name ("overall" for the bounds over all repeats)
  std::string repeat;  ///< the repeat's label, or "all"
  std::string metric;  ///< "rmse_m", "failure_rate", "autonomous", ...
  std::string unit;    ///< "m", "s", "inliers", "repeats", "" (a fraction or a yes/no)
  std::string op;      ///< "<=", ">=" or "=="
  double bound = 0.0;
  double value = 0.0;
  bool passed = false;
  double time_s = 0.0;  ///< the repeat's wall time (0 for overall checks), for JUnit

  /// "rmse_m = 0.031 m, bound <= 0.05 m".
  std::string Text() const;
};

/// The checks of `e` on the repeats of a summary (summary.json's "repeats" array): every selected
/// repeat against every bound set, a failed check "repeats_selected >= 1" for an expectation that
/// selects none of them (a mistyped label or range), then the overall bounds over all of them.
std::vector<Check> CheckExpectations(const Expectations& e, const nlohmann::json& repeats);

/// Only the "repeats_selected >= 1" checks, over `repeats`.
std::vector<Check> CheckSelections(const Expectations& e, const nlohmann::json& repeats);

/// `e` with only the per-repeat expectations that select the repeat of this label and local
/// date-time ("YYYY-MM-DDTHH:MM"), and no overall bounds: what a run of that one repeat checks.
Expectations ForOneRepeat(const Expectations& e, const std::string& label,
                          const std::string& datetime);

/// Only the overall bounds, over `repeats`.
std::vector<Check> CheckOverall(const OverallExpectation& overall, const nlohmann::json& repeats);

/// {"passed": bool, "checks": [...]} for summary.json.
nlohmann::json ChecksJson(const std::vector<Check>& checks);

/// Whether every check passed.
bool AllPassed(const std::vector<Check>& checks);

/// A JUnit test suite of checks, read back from ChecksJson's "checks".
struct JunitSuite {
  std::string name;  ///< the scenario (or the sweep's run id)
  double time_s = 0.0;
  nlohmann::json checks = nlohmann::json::array();
};

/// JUnit XML (testsuites > testsuite > testcase > failure) with one test case per check: its name
/// "LABEL: EXPECTATION: METRIC OP BOUND", classname "SUITE.LABEL", time the repeat's wall time, and
/// for a failed check a <failure> whose message gives the measured value and the bound.
std::string JunitXml(const std::vector<JunitSuite>& suites);

/// A short Markdown table of the repeats of one or more summaries (name -> summary.json), with the
/// failed expectations listed under it, for a CI job's summary page. `more_checks` adds checks
/// made outside the summaries (name -> ChecksJson), such as a sweep group's bounds.
std::string SummaryMarkdown(
    const std::vector<std::pair<std::string, nlohmann::json>>& summaries,
    const std::vector<std::pair<std::string, nlohmann::json>>& more_checks = {});

/// A metric that `vtrbench diff` compares, and which way is better.
struct DiffMetric {
  std::string name;  ///< as in Tolerance maps and the output
  std::string unit;
  bool higher_is_better = false;
};

/// The compared metrics: autonomous, rmse_m, max_error_m, failure_rate,
/// vo_distance_during_failures_m, median_inliers.
const std::vector<DiffMetric>& DiffMetrics();

/// A repeat's value of a metric of DiffMetrics() (or of a check), from its summary.json object.
/// The failure rate is failures over attempts; a repeat that never tried to localize has rate 1.
double MetricOf(const nlohmann::json& repeat, const std::string& metric);

/// A number as the outputs print it: up to 6 significant digits, no trailing zeros.
std::string ShortNumber(double value);

}  // namespace vtrb::scenarios
