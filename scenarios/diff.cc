#include "scenarios/diff.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "robot/util/input_error.h"
#include "scenarios/scenario.h"
#include "scenarios/version.h"

namespace vtrb::scenarios {
namespace {

namespace fs = std::filesystem;

/// A results folder read: its repeats by key, in order, and the scenario file that made them.
struct Results {
  bool sweep = false;
  std::vector<std::pair<std::string, nlohmann::json>> repeats;
  fs::path scenario_file;  ///< empty when the folder holds none
};

/// A results file, of a format version this build reads (`newest`; files before versions were
/// written have none).
nlohmann::json ReadJson(const fs::path& file, int newest) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open file");
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded()) throw InputError(file.string() + ": not valid JSON");
  const nlohmann::json version =
      json.is_object() ? json.value("format_version", nlohmann::json(0)) : nlohmann::json(0);
  if (!version.is_number_integer() || version.get<int>() > newest) {
    throw InputError(file.string() + ": format version " + version.dump() + ", this build reads " +
                     std::to_string(newest) + " and before");
  }
  return json;
}

/// The repeats of one summary, checked for the keys the diff reads.
void AddRepeats(const nlohmann::json& summary, const fs::path& file, const std::string& prefix,
                Results& results) {
  try {
    for (const auto& repeat : summary.at("repeats")) {
      for (const DiffMetric& metric : DiffMetrics()) MetricOf(repeat, metric.name);
      results.repeats.emplace_back(prefix + repeat.at("label").get<std::string>(), repeat);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a vtrbench summary (" + e.what() + ")");
  }
}

Results ReadResults(const fs::path& dir) {
  Results results;
  if (fs::exists(dir / "summary.json")) {
    AddRepeats(ReadJson(dir / "summary.json", kSummaryFormatVersion), dir / "summary.json", "",
               results);
    if (fs::exists(dir / "scenario.yaml")) results.scenario_file = dir / "scenario.yaml";
    return results;
  }
  if (!fs::exists(dir / "sweep.json")) {
    throw InputError(dir.string() +
                     ": holds neither summary.json (vtrbench run) nor sweep.json (vtrbench sweep)");
  }
  results.sweep = true;
  const nlohmann::json sweep = ReadJson(dir / "sweep.json", kSweepFormatVersion);
  try {
    for (const auto& run : sweep.at("runs")) {
      const std::string id = run.at("id").get<std::string>();
      if (run.at("summary").is_null()) continue;  // missing in an incomplete sweep
      AddRepeats(run.at("summary"), dir / "sweep.json", id + "/", results);
      const fs::path scenario = dir / "runs" / id / "scenario.yaml";
      if (results.scenario_file.empty() && fs::exists(scenario)) results.scenario_file = scenario;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError((dir / "sweep.json").string() + ": not a vtrbench sweep (" + e.what() + ")");
  }
  return results;
}

}  // namespace

std::pair<std::string, Tolerance> ParseTolerance(const std::string& text,
                                                 const std::string& option) {
  const std::size_t equals = text.find('=');
  std::string names;
  for (const DiffMetric& metric : DiffMetrics()) names += (names.empty() ? "" : ", ") + metric.name;
  const std::string metric = text.substr(0, equals);
  const bool known = std::any_of(DiffMetrics().begin(), DiffMetrics().end(),
                                 [&](const DiffMetric& m) { return m.name == metric; });
  if (equals == std::string::npos || !known) {
    throw InputError(option + ": '" + text + "' is not METRIC=VALUE or METRIC=VALUE% with METRIC " +
                     "one of " + names);
  }
  std::string value = text.substr(equals + 1);
  Tolerance tolerance;
  tolerance.is_relative = !value.empty() && value.back() == '%';
  if (tolerance.is_relative) value.pop_back();
  double number = -1.0;
  std::istringstream in(value);
  if (!(in >> number) || !in.eof() || number < 0.0) {
    throw InputError(option + ": '" + text + "' needs a value >= 0 after '='");
  }
  (tolerance.is_relative ? tolerance.relative : tolerance.absolute) =
      tolerance.is_relative ? number / 100.0 : number;
  return {metric, tolerance};
}

DiffResult DiffResults(const fs::path& base_dir, const fs::path& new_dir,
                       const std::map<std::string, Tolerance>& overrides) {
  const Results base = ReadResults(base_dir);
  const Results now = ReadResults(new_dir);
  if (base.sweep != now.sweep) {
    throw InputError(new_dir.string() + ": is a " + (now.sweep ? "sweep" : "run") + " but " +
                     base_dir.string() + " is a " + (base.sweep ? "sweep" : "run"));
  }

  // Tolerances: the baseline scenario's (a change cannot loosen its own gate), then the command
  // line's.
  std::map<std::string, Tolerance> tolerances;
  if (!base.scenario_file.empty()) {
    tolerances = LoadScenario(base.scenario_file).expectations.regression;
  }
  for (const auto& [metric, tolerance] : overrides) tolerances[metric] = tolerance;

  // Every repeat of the baseline against the new one of the same key.
  DiffResult diff;
  const auto find = [](const Results& results, const std::string& key) {
    return std::find_if(results.repeats.begin(), results.repeats.end(),
                        [&](const auto& entry) { return entry.first == key; });
  };
  for (const auto& [key, base_repeat] : base.repeats) {
    const auto found = find(now, key);
    if (found == now.repeats.end()) {
      diff.missing.push_back(key);
      ++diff.regressions;
      continue;
    }
    for (const DiffMetric& metric : DiffMetrics()) {
      DiffRow row{.repeat = key, .metric = metric.name};
      row.base = MetricOf(base_repeat, metric.name);
      row.now = MetricOf(found->second, metric.name);
      row.worsening = metric.higher_is_better ? row.base - row.now : row.now - row.base;
      if (tolerances.contains(metric.name)) row.tolerance = tolerances.at(metric.name);
      row.regression = row.worsening > row.tolerance.AllowedFrom(row.base);
      diff.regressions += row.regression ? 1 : 0;
      diff.rows.push_back(row);
    }
  }
  for (const auto& entry : now.repeats) {
    if (find(base, entry.first) == base.repeats.end()) diff.added.push_back(entry.first);
  }
  return diff;
}

std::string DiffTable(const DiffResult& diff) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-24s %-30s %12s %12s %12s %-12s %s\n", "repeat", "metric",
                "base", "new", "change", "tolerance", "verdict");
  out << line;
  for (const DiffRow& row : diff.rows) {
    const char* verdict = row.regression      ? "REGRESSION"
                          : row.worsening > 0 ? "worse"
                          : row.worsening < 0 ? "better"
                                              : "same";
    std::snprintf(line, sizeof(line), "%-24s %-30s %12s %12s %12s %-12s %s\n", row.repeat.c_str(),
                  row.metric.c_str(), ShortNumber(row.base).c_str(), ShortNumber(row.now).c_str(),
                  ((row.now > row.base ? "+" : "") + ShortNumber(row.now - row.base)).c_str(),
                  row.tolerance.Text().c_str(), verdict);
    out << line;
  }
  for (const std::string& key : diff.missing) {
    out << key << ": in the baseline, missing from the new results (REGRESSION)\n";
  }
  for (const std::string& key : diff.added) out << key << ": new (not in the baseline)\n";
  out << diff.regressions << " regression" << (diff.regressions == 1 ? "" : "s") << "\n";
  return out.str();
}

}  // namespace vtrb::scenarios
