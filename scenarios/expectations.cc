#include "scenarios/expectations.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "robot/util/mjcf_text.h"

namespace vtrb::scenarios {
namespace {

/// Minutes since midnight of "HH:MM", or -1 when it is not a time of day.
int MinutesOfDay(const std::string& text) {
  if (text.size() != 5 || text[2] != ':') return -1;
  for (const int i : {0, 1, 3, 4}) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return -1;
  }
  const int hours = std::stoi(text.substr(0, 2));
  const int minutes = std::stoi(text.substr(3, 2));
  if (hours > 23 || minutes > 59) return -1;
  return hours * 60 + minutes;
}

/// The unit of a metric, for messages.
std::string UnitOf(const std::string& metric) {
  if (metric.ends_with("_m")) return "m";
  if (metric.ends_with("_s")) return "s";
  if (metric == "median_inliers") return "inliers";
  if (metric == "autonomous_repeats" || metric == "repeats_selected") return "repeats";
  return "";
}

/// `text` as a double-quoted YAML scalar.
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// `text` for a Markdown table cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

/// Escapes text for XML attributes and content.
std::string Xml(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Check Bound(const std::string& name, const std::string& repeat, const std::string& metric,
            const std::string& op, double bound, double value, double time_s) {
  Check check{.name = name,
              .repeat = repeat,
              .metric = metric,
              .unit = UnitOf(metric),
              .op = op,
              .bound = bound,
              .value = value,
              .time_s = time_s};
  check.passed = op == "<=" ? value <= bound : op == ">=" ? value >= bound : value == bound;
  return check;
}

}  // namespace

std::string ShortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

bool RepeatSelector::Selects(const std::string& label, const std::string& datetime) const {
  if (!labels.empty() && std::find(labels.begin(), labels.end(), label) == labels.end()) {
    return false;
  }
  if (from.empty()) return true;
  const int minute = datetime.size() >= 16 ? MinutesOfDay(datetime.substr(11, 5)) : -1;
  const int lo = MinutesOfDay(from);
  const int hi = MinutesOfDay(to);
  if (minute < 0) return false;
  return lo <= hi ? (minute >= lo && minute <= hi) : (minute >= lo || minute <= hi);
}

double Tolerance::AllowedFrom(double base) const {
  return is_relative ? relative * std::abs(base) : absolute;
}

std::string Tolerance::Text() const {
  return is_relative ? "rel " + ShortNumber(relative * 100.0) + "%"
                     : "abs " + ShortNumber(absolute);
}

namespace {

RepeatSelector ReadSelector(yaml::MapReader& item) {
  RepeatSelector selector;
  yaml::MapReader select = item.Child("select");
  select.Optional("labels", selector.labels);
  select.Optional("from", selector.from);
  select.Optional("to", selector.to);
  select.Check(selector.from.empty() == selector.to.empty(), selector.from.empty() ? "to" : "from",
               "given together with '" + std::string(selector.from.empty() ? "from" : "to") + "'");
  if (!selector.from.empty()) {
    select.Check(MinutesOfDay(selector.from) >= 0, "from", "a local time HH:MM");
    select.Check(MinutesOfDay(selector.to) >= 0, "to", "a local time HH:MM");
  }
  select.Finish();
  return selector;
}

/// A per-repeat bound over the repeats its `select` names.
RepeatExpectation ReadRepeatExpectation(yaml::MapReader& item) {
  RepeatExpectation r;
  item.Required("name", r.name);
  item.Check(!r.name.empty(), "name", "a non-empty name");
  r.select = ReadSelector(item);
  bool autonomous = true;
  if (item.Optional("autonomous", autonomous)) r.autonomous = autonomous;
  // Bounds in metres and seconds, >= 0.
  for (auto [key, field] :
       {std::pair{"max_rmse_m", &r.max_rmse_m}, std::pair{"max_error_m", &r.max_error_m},
        std::pair{"max_vo_distance_during_failures_m", &r.max_vo_distance_during_failures_m},
        std::pair{"min_median_inliers", &r.min_median_inliers},
        std::pair{"max_wall_s", &r.max_wall_s}}) {
    double value = 0.0;
    if (item.Optional(key, value)) {
      item.Check(value >= 0.0, key, ">= 0");
      *field = value;
    }
  }
  double rate = 0.0;
  if (item.Optional("max_failure_rate", rate)) {
    item.Check(rate >= 0.0 && rate <= 1.0, "max_failure_rate", "in [0, 1] (failures/attempts)");
    r.max_failure_rate = rate;
  }
  item.Finish();
  return r;
}

/// Bounds over all repeats.
OverallExpectation ReadOverall(yaml::MapReader& map) {
  OverallExpectation o;
  yaml::MapReader overall = map.Child("overall");
  double value = 0.0;
  if (overall.Optional("max_mean_rmse_m", value)) {
    overall.Check(value >= 0.0, "max_mean_rmse_m", ">= 0 m");
    o.max_mean_rmse_m = value;
  }
  if (overall.Optional("max_failure_rate", value)) {
    overall.Check(value >= 0.0 && value <= 1.0, "max_failure_rate", "in [0, 1]");
    o.max_failure_rate = value;
  }
  int count = 0;
  if (overall.Optional("min_autonomous", count)) {
    overall.Check(count >= 0, "min_autonomous", ">= 0 repeats");
    o.min_autonomous = count;
  }
  overall.Finish();
  return o;
}

/// The tolerances of `vtrbench diff`: per metric, {abs: x} or {rel: fraction}.
std::map<std::string, Tolerance> ReadRegression(yaml::MapReader& map) {
  std::map<std::string, Tolerance> tolerances;
  yaml::MapReader regression = map.Child("regression");
  for (const DiffMetric& metric : DiffMetrics()) {
    if (!regression.Has(metric.name)) continue;
    yaml::MapReader tolerance = regression.Child(metric.name);
    Tolerance t;
    const bool absolute = tolerance.Optional("abs", t.absolute);
    t.is_relative = tolerance.Optional("rel", t.relative);
    if (!absolute && !t.is_relative) {
      regression.Fail(metric.name,
                      "needs abs (in the metric's unit) or rel (a fraction of the "
                      "baseline)");
    }
    tolerance.Check(!(absolute && t.is_relative), "rel",
                    "given alone: a tolerance is either abs (in the metric's unit) or rel (a "
                    "fraction of the baseline)");
    tolerance.Check(t.absolute >= 0.0, "abs", ">= 0");
    tolerance.Check(t.relative >= 0.0 && t.relative <= 10.0, "rel", "in [0, 10]");
    tolerance.Finish();
    tolerances[metric.name] = t;
  }
  regression.Finish();
  return tolerances;
}

}  // namespace

Expectations ReadExpectations(yaml::MapReader& map) {
  Expectations e;
  for (yaml::MapReader& item : map.ChildList("repeats")) {
    e.repeats.push_back(ReadRepeatExpectation(item));
  }
  e.overall = ReadOverall(map);
  e.regression = ReadRegression(map);
  map.Finish();
  return e;
}

std::string ExpectationsYaml(const Expectations& e, int indent) {
  if (e.empty() && e.regression.empty()) return "";
  const std::string pad(indent, ' ');
  std::ostringstream out;
  if (!e.repeats.empty()) out << pad << "repeats:\n";
  for (const RepeatExpectation& r : e.repeats) {
    out << pad << "  - name: " << Quoted(r.name) << "\n";
    if (!r.select.labels.empty() || !r.select.from.empty()) {
      out << pad << "    select: {";
      std::string separator;
      if (!r.select.labels.empty()) {
        out << "labels: [";
        for (std::size_t i = 0; i < r.select.labels.size(); ++i) {
          out << (i ? ", " : "") << Quoted(r.select.labels[i]);
        }
        out << "]";
        separator = ", ";
      }
      if (!r.select.from.empty()) {
        out << separator << "from: " << Quoted(r.select.from) << ", to: " << Quoted(r.select.to);
      }
      out << "}\n";
    }
    if (r.autonomous)
      out << pad << "    autonomous: " << (*r.autonomous ? "true" : "false") << "\n";
    for (auto [key, field] :
         {std::pair{"max_rmse_m", &r.max_rmse_m}, std::pair{"max_error_m", &r.max_error_m},
          std::pair{"max_failure_rate", &r.max_failure_rate},
          std::pair{"max_vo_distance_during_failures_m", &r.max_vo_distance_during_failures_m},
          std::pair{"min_median_inliers", &r.min_median_inliers},
          std::pair{"max_wall_s", &r.max_wall_s}}) {
      if (*field) out << pad << "    " << key << ": " << MjcfNumber(**field) << "\n";
    }
  }
  if (!e.overall.empty()) {
    out << pad << "overall:\n";
    if (e.overall.max_mean_rmse_m) {
      out << pad << "  max_mean_rmse_m: " << MjcfNumber(*e.overall.max_mean_rmse_m) << "\n";
    }
    if (e.overall.max_failure_rate) {
      out << pad << "  max_failure_rate: " << MjcfNumber(*e.overall.max_failure_rate) << "\n";
    }
    if (e.overall.min_autonomous) {
      out << pad << "  min_autonomous: " << *e.overall.min_autonomous << "\n";
    }
  }
  if (!e.regression.empty()) out << pad << "regression:\n";
  for (const auto& [metric, t] : e.regression) {
    out << pad << "  " << metric << ": {" << (t.is_relative ? "rel: " : "abs: ")
        << MjcfNumber(t.is_relative ? t.relative : t.absolute) << "}\n";
  }
  return out.str();
}

std::string Check::Text() const {
  const std::string u = unit.empty() ? "" : " " + unit;
  const bool yes_no = metric == "autonomous";
  const std::string shown = yes_no ? (value != 0.0 ? "true" : "false") : ShortNumber(value) + u;
  const std::string limit = yes_no ? (bound != 0.0 ? "true" : "false") : ShortNumber(bound) + u;
  return metric + " = " + shown + ", bound " + op + " " + limit;
}

double MetricOf(const nlohmann::json& repeat, const std::string& metric) {
  if (metric == "autonomous") return repeat.at("autonomous").get<bool>() ? 1.0 : 0.0;
  if (metric == "failure_rate") {
    const int attempts = repeat.at("localization_attempts").get<int>();
    const int failures = repeat.at("localization_failures").get<int>();
    return attempts > 0 ? static_cast<double>(failures) / attempts : 1.0;
  }
  if (metric == "median_inliers") return repeat.at("inliers").at("median").get<double>();
  return repeat.at(metric).get<double>();
}

std::vector<Check> CheckOverall(const OverallExpectation& overall, const nlohmann::json& repeats) {
  std::vector<Check> checks;
  double sum_rmse = 0.0;
  int attempts = 0;
  int failures = 0;
  int autonomous = 0;
  for (const auto& r : repeats) {
    sum_rmse += r.at("rmse_m").get<double>();
    attempts += r.at("localization_attempts").get<int>();
    failures += r.at("localization_failures").get<int>();
    autonomous += r.at("autonomous").get<bool>() ? 1 : 0;
  }
  const double count = static_cast<double>(repeats.size());
  if (overall.max_mean_rmse_m) {
    checks.push_back(Bound("overall", "all", "mean_rmse_m", "<=", *overall.max_mean_rmse_m,
                           count > 0 ? sum_rmse / count : 0.0, 0.0));
  }
  if (overall.max_failure_rate) {
    checks.push_back(Bound("overall", "all", "failure_rate", "<=", *overall.max_failure_rate,
                           attempts > 0 ? static_cast<double>(failures) / attempts : 1.0, 0.0));
  }
  if (overall.min_autonomous) {
    checks.push_back(Bound("overall", "all", "autonomous_repeats", ">=", *overall.min_autonomous,
                           autonomous, 0.0));
  }
  return checks;
}

std::vector<Check> CheckExpectations(const Expectations& e, const nlohmann::json& repeats) {
  std::vector<Check> checks;
  for (const auto& repeat : repeats) {
    const std::string label = repeat.at("label").get<std::string>();
    const double wall_s = repeat.at("wall_s").get<double>();
    for (const RepeatExpectation& x : e.repeats) {
      if (!x.select.Selects(label, repeat.at("datetime").get<std::string>())) continue;
      const auto add = [&](const std::string& metric, const char* op, double bound) {
        checks.push_back(Bound(x.name, label, metric, op, bound, MetricOf(repeat, metric), wall_s));
      };
      if (x.autonomous) add("autonomous", "==", *x.autonomous ? 1.0 : 0.0);
      if (x.max_rmse_m) add("rmse_m", "<=", *x.max_rmse_m);
      if (x.max_error_m) add("max_error_m", "<=", *x.max_error_m);
      if (x.max_failure_rate) add("failure_rate", "<=", *x.max_failure_rate);
      if (x.max_vo_distance_during_failures_m) {
        add("vo_distance_during_failures_m", "<=", *x.max_vo_distance_during_failures_m);
      }
      if (x.min_median_inliers) add("median_inliers", ">=", *x.min_median_inliers);
      if (x.max_wall_s) add("wall_s", "<=", *x.max_wall_s);
    }
  }
  for (const std::vector<Check>& more :
       {CheckSelections(e, repeats), CheckOverall(e.overall, repeats)}) {
    checks.insert(checks.end(), more.begin(), more.end());
  }
  return checks;
}

std::vector<Check> CheckSelections(const Expectations& e, const nlohmann::json& repeats) {
  std::vector<Check> checks;
  for (const RepeatExpectation& x : e.repeats) {
    const auto selected = std::count_if(repeats.begin(), repeats.end(), [&](const auto& r) {
      return x.select.Selects(r.at("label").template get<std::string>(),
                              r.at("datetime").template get<std::string>());
    });
    if (selected == 0) checks.push_back(Bound(x.name, "all", "repeats_selected", ">=", 1, 0, 0));
  }
  return checks;
}

Expectations ForOneRepeat(const Expectations& e, const std::string& label,
                          const std::string& datetime) {
  Expectations one;
  one.regression = e.regression;
  for (const RepeatExpectation& x : e.repeats) {
    if (x.select.Selects(label, datetime)) one.repeats.push_back(x);
  }
  return one;
}

bool AllPassed(const std::vector<Check>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed; });
}

nlohmann::json ChecksJson(const std::vector<Check>& checks) {
  nlohmann::json list = nlohmann::json::array();
  for (const Check& c : checks) {
    list.push_back({{"name", c.name},
                    {"repeat", c.repeat},
                    {"metric", c.metric},
                    {"unit", c.unit},
                    {"op", c.op},
                    {"bound", c.bound},
                    {"value", c.value},
                    {"passed", c.passed},
                    {"time_s", c.time_s},
                    {"text", c.Text()}});
  }
  return {{"passed", AllPassed(checks)}, {"checks", list}};
}

std::string JunitXml(const std::vector<JunitSuite>& suites) {
  int tests = 0;
  int failures = 0;
  double time_s = 0.0;
  std::ostringstream body;
  for (const JunitSuite& suite : suites) {
    int suite_failures = 0;
    for (const auto& c : suite.checks) suite_failures += c.at("passed").get<bool>() ? 0 : 1;
    tests += static_cast<int>(suite.checks.size());
    failures += suite_failures;
    time_s += suite.time_s;
    body << "  <testsuite name=\"" << Xml(suite.name) << "\" tests=\"" << suite.checks.size()
         << "\" failures=\"" << suite_failures << "\" errors=\"0\" skipped=\"0\" time=\""
         << ShortNumber(suite.time_s) << "\">\n";
    for (const auto& c : suite.checks) {
      const std::string repeat = c.at("repeat").get<std::string>();
      const std::string unit = c.at("unit").get<std::string>();
      const std::string metric = c.at("metric").get<std::string>();
      const std::string bound =
          metric == "autonomous"
              ? (c.at("bound").get<double>() != 0.0 ? "true" : "false")
              : ShortNumber(c.at("bound").get<double>()) + (unit.empty() ? "" : " " + unit);
      const std::string name = repeat + ": " + c.at("name").get<std::string>() + ": " + metric +
                               " " + c.at("op").get<std::string>() + " " + bound;
      body << "    <testcase name=\"" << Xml(name) << "\" classname=\""
           << Xml(suite.name + "." + repeat) << "\" time=\""
           << ShortNumber(c.at("time_s").get<double>()) << "\"";
      if (c.at("passed").get<bool>()) {
        body << "/>\n";
      } else {
        const std::string text = c.at("text").get<std::string>();
        body << ">\n      <failure message=\"" << Xml(text) << "\" type=\"expectation\">"
             << Xml(text) << "</failure>\n    </testcase>\n";
      }
    }
    body << "  </testsuite>\n";
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"vtrbench\" tests=\""
      << tests << "\" failures=\"" << failures << "\" errors=\"0\" time=\"" << ShortNumber(time_s)
      << "\">\n"
      << body.str() << "</testsuites>\n";
  return out.str();
}

std::string SummaryMarkdown(
    const std::vector<std::pair<std::string, nlohmann::json>>& summaries,
    const std::vector<std::pair<std::string, nlohmann::json>>& more_checks) {
  std::ostringstream table;
  std::vector<std::string> failed;
  int checks = 0;
  const auto count = [&](const std::string& name, const nlohmann::json& expectations) {
    for (const auto& c : expectations.at("checks")) {
      ++checks;
      if (!c.at("passed").get<bool>()) {
        failed.push_back(name + ", " + c.at("repeat").get<std::string>() + ", " +
                         c.at("name").get<std::string>() + ": " + c.at("text").get<std::string>());
      }
    }
  };
  table << "| run | repeat | autonomous | RMSE (m) | max error (m) | failures / attempts | "
           "on VO (m) | median inliers | wall (s) |\n"
           "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, summary] : summaries) {
    for (const auto& r : summary.at("repeats")) {
      char figures[160];
      std::snprintf(figures, sizeof(figures), " %.3f | %.3f | %d / %d | %.1f | %g | %.0f |\n",
                    r.at("rmse_m").get<double>(), r.at("max_error_m").get<double>(),
                    r.at("localization_failures").get<int>(),
                    r.at("localization_attempts").get<int>(),
                    r.at("vo_distance_during_failures_m").get<double>(),
                    r.at("inliers").at("median").get<double>(), r.at("wall_s").get<double>());
      table << "| " << Cell(name) << " | " << Cell(r.at("label").get<std::string>()) << " | "
            << (r.at("autonomous").get<bool>() ? "yes" : "**no**") << " |" << figures;
    }
    if (summary.contains("expectations")) count(name, summary.at("expectations"));
  }
  for (const auto& [name, expectations] : more_checks) count(name, expectations);
  std::ostringstream out;
  out << "### vtrbench: ";
  if (checks == 0) {
    out << "no expectations set\n\n";
  } else if (failed.empty()) {
    out << "all " << checks << " expectations held\n\n";
  } else {
    out << failed.size() << " of " << checks << " expectations failed\n\n";
  }
  out << table.str();
  if (!failed.empty()) {
    out << "\nFailed:\n\n";
    for (const std::string& line : failed) out << "- " << line << "\n";
  }
  return out.str();
}

const std::vector<DiffMetric>& DiffMetrics() {
  static const std::vector<DiffMetric> metrics = {
      {"autonomous", "", true},
      {"rmse_m", "m", false},
      {"max_error_m", "m", false},
      {"failure_rate", "", false},
      {"vo_distance_during_failures_m", "m", false},
      {"median_inliers", "inliers", true},
  };
  return metrics;
}

}  // namespace vtrb::scenarios
