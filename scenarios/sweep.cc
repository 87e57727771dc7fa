#include "scenarios/sweep.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "config/yaml_reader.h"
#include "robot/util/atomic_file.h"
#include "robot/util/fnv1a.h"
#include "robot/util/input_error.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"
#include "scenarios/teach_folder.h"
#include "scenarios/version.h"

namespace vtrb::scenarios {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// The low 32 bits of a text's FNV-1a hash, as 8 hex digits.
std::string Hex8(const std::string& text) {
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08llx",
                static_cast<unsigned long long>(Fnv1a64(text) & 0xffffffffull));
  return hex;
}

/// A YAML value as JSON: scalars become booleans, integers, numbers or strings.
nlohmann::json YamlToJson(const YAML::Node& node) {
  if (node.IsSequence()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& element : node) out.push_back(YamlToJson(element));
    return out;
  }
  if (node.IsMap()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& item : node) out[item.first.Scalar()] = YamlToJson(item.second);
    return out;
  }
  if (!node.IsScalar()) return nullptr;
  const std::string& text = node.Scalar();
  if (text == "true") return true;
  if (text == "false") return false;
  char* end = nullptr;
  const long long integer = std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && *end == '\0') return integer;
  const double number = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return number;
  return text;
}

/// A value as it appears in a run id: scalars as written, lists joined by '+'.
std::string SlugOf(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  std::string out;
  if (node.IsSequence()) {
    for (const auto& element : node) out += (out.empty() ? "" : "+") + SlugOf(element);
  }
  return out;
}

/// Keeps [A-Za-z0-9._-], maps the rest to '-' (no two in a row).
std::string Sanitize(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    if (keep) {
      out += c;
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

std::vector<std::string> SplitDots(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream in(key);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

/// Sets the dotted field `parts[i..]` of mapping `node` to a copy of `value`, creating mappings.
void SetField(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
              const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = YAML::Clone(value);
    return;
  }
  if (!node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  SetField(node[parts[i]], parts, i + 1, value);
}

/// A world given as a relative file is made absolute, so that runs/<id>/run.yaml finds it.
void AbsoluteWorldFile(YAML::Node scenario) {
  const YAML::Node world = scenario["world"];
  if (!world.IsScalar()) return;
  const std::string text = world.Scalar();
  if (text.size() > 5 && text.ends_with(".yaml") && fs::path(text).is_relative()) {
    scenario["world"] = fs::absolute(text).lexically_normal().string();
  }
}

std::string Emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

/// UTC date-time now, for attempt records.
std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

void AppendLine(const fs::path& file, const std::string& line) {
  std::ofstream out(file, std::ios::app);
  out << line << "\n";
}

bool Finished(const fs::path& run_dir) { return fs::exists(run_dir / "summary.json"); }

/// A line about a finished run's summary: autonomous repeats and the worst RMSE.
std::string Outcome(const fs::path& run_dir) {
  try {
    std::ifstream in(run_dir / "summary.json");
    const nlohmann::json summary = nlohmann::json::parse(in);
    int autonomous = 0;
    double worst_rmse = 0.0;
    for (const auto& r : summary.at("repeats")) {
      autonomous += r.at("autonomous").get<bool>() ? 1 : 0;
      worst_rmse = std::max(worst_rmse, r.at("rmse_m").get<double>());
    }
    char text[96];
    std::snprintf(text, sizeof(text), "autonomous %d/%zu, worst RMSE %.3f m", autonomous,
                  summary.at("repeats").size(), worst_rmse);
    return text;
  } catch (const std::exception& e) {
    return std::string("unreadable summary: ") + e.what();
  }
}

}  // namespace

namespace {

/// Files a chain of sweep `base:` keys may hold, the first included: more is a cycle or a mistake.
constexpr int kMaxSweepBaseDepth = 8;

Sweep LoadSweepAtDepth(const fs::path& file, int depth);

/// The sweep file's document with its `base:` merged in. The base, another sweep file relative to
/// this one, is first loaded and checked on its own (its errors name its own lines); then this
/// file's keys replace the base's, except `grid`, whose keys replace the base's values in their
/// place and add the new ones after them. The base's scenario file is made absolute.
YAML::Node SweepDocument(const fs::path& file, int depth) {
  YAML::Node document = yaml::LoadFile(file);
  if (!document.IsMap() || !document["base"].IsDefined()) return document;
  yaml::MapReader root(document, file.string(), "");
  std::string base;
  root.Required("base", base);
  root.Check(depth + 1 < kMaxSweepBaseDepth, "base",
             "a chain of at most " + std::to_string(kMaxSweepBaseDepth) + " files (no cycle)");
  root.Check(document["name"].IsDefined(), "name", "given: a sweep on a base needs its own name");
  fs::path base_file = base;
  if (base_file.is_relative()) base_file = fs::absolute(file).parent_path() / base;
  base_file = base_file.lexically_normal();
  std::error_code error;
  root.Check(fs::is_regular_file(base_file, error), "base",
             "a sweep file (relative to this one); " + base_file.string() + " is none");
  LoadSweepAtDepth(base_file, depth + 1);  // the base's own errors, at its lines
  YAML::Node merged = SweepDocument(base_file, depth + 1);
  if (merged["scenario"].IsScalar()) {
    const fs::path scenario = merged["scenario"].as<std::string>();
    if (scenario.is_relative()) {
      merged["scenario"] = (base_file.parent_path() / scenario).lexically_normal().string();
    }
  }
  for (const auto& item : document) {
    const std::string key = item.first.Scalar();
    if (key == "base") continue;
    if (key == "grid" && item.second.IsMap() && merged["grid"].IsMap()) {
      for (const auto& point : item.second) merged["grid"][point.first.Scalar()] = point.second;
    } else {
      merged[key] = item.second;
    }
  }
  return merged;
}

/// Reads a sweep file into its runs (LoadSweep): the base scenario, the grid, and each point's
/// runs.
class SweepLoader {
 public:
  /// `depth`: how many files of a chain of bases came before this one.
  SweepLoader(const fs::path& file, int depth)
      : file_(file), document_(SweepDocument(file, depth)), root_(document_, file.string(), "") {
    sweep_.file = file.string();
    base_file_ = file.string();
  }

  Sweep Load() {
    root_.Required("name", sweep_.name);
    root_.Check(!sweep_.name.empty() && Sanitize(sweep_.name) == sweep_.name, "name",
                "a non-empty name of letters, digits, '.', '_' and '-'");
    ReadBase();
    // Overrides of the base's repeats, and how repeats make runs.
    if (document_["repeats"].IsDefined()) {
      root_.Child("repeats");  // checks that it is a mapping; the scenario reader checks its fields
      base_["repeats"] = YAML::Clone(document_["repeats"]);
    }
    root_.Optional("split_repeats", sweep_.split_repeats);
    root_.Optional("share_teach", sweep_.share_teach);
    ReadGrid();
    root_.Finish();

    // Expand the grid's product, first key outermost (odometer order, last key fastest).
    std::vector<std::size_t> index(sweep_.grid_keys.size(), 0);
    for (bool more = true; more;) {
      AddPoint(index);
      more = false;
      for (std::size_t k = index.size(); k-- > 0;) {
        if (++index[k] < grid_values_[k].size()) {
          more = true;
          break;
        }
        index[k] = 0;
      }
    }

    // Ids must be unique (two points that generate the same scenario are one run).
    std::map<std::string, std::size_t> seen;
    for (const SweepRun& run : sweep_.runs) {
      if (!seen.emplace(run.id, 0).second) {
        throw InputError(sweep_.file + ": field 'grid': two points generate the same run '" +
                         run.id + "' (a repeated value?)");
      }
    }
    return std::move(sweep_);
  }

 private:
  /// The base scenario: a file (relative to the sweep file) or an inline mapping.
  void ReadBase() {
    if (!document_.IsMap() || !document_["scenario"].IsDefined()) {
      root_.Fail("scenario", "is required");
    }
    if (document_["scenario"].IsScalar()) {
      std::string path;
      root_.Required("scenario", path);
      const fs::path resolved =
          fs::path(path).is_absolute() ? fs::path(path) : file_.parent_path() / path;
      base_file_ = resolved.string();
      std::error_code error;  // a name the file system cannot look up (too long) is missing too
      if (!fs::is_regular_file(resolved, error)) {
        root_.Check(false, "scenario",
                    "a scenario file or a mapping ('" + base_file_ + "' is missing)");
      }
      base_ = yaml::LoadFile(resolved);
    } else {
      root_.Child("scenario", true);  // checks that it is a mapping
      base_ = YAML::Clone(document_["scenario"]);
    }
    if (!base_.IsMap()) root_.Fail("scenario", "must be a scenario file or a mapping");
  }

  /// The grid: dotted scenario fields, each with a non-empty list of values.
  void ReadGrid() {
    if (!document_["grid"].IsDefined() || document_["grid"].IsNull()) return;
    root_.Child("grid");  // checks that it is a mapping
    for (const auto& item : document_["grid"]) {
      const std::string key = item.first.Scalar();
      const std::string where = yaml::Where(file_.string(), item.first);
      const std::vector<std::string> parts = SplitDots(key);
      bool valid = !parts.empty();
      for (const auto& part : parts) valid = valid && !part.empty() && Sanitize(part) == part;
      if (!valid || key == "name") {
        throw InputError(where + ": field 'grid." + key +
                         "': not a dotted scenario field (name is set by the sweep)");
      }
      if (!item.second.IsSequence() || item.second.size() == 0) {
        throw InputError(where + ": field 'grid." + key + "' must be a non-empty list of values");
      }
      sweep_.grid_keys.push_back(key);
      grid_parts_.push_back(parts);
      grid_values_.push_back(item.second);
      grid_key_nodes_.push_back(item.first);
    }
  }

  /// The runs of the grid point `index`: one, or one per repeat time.
  void AddPoint(const std::vector<std::size_t>& index) {
    YAML::Node scenario = YAML::Clone(base_);
    nlohmann::json params = nlohmann::json::object();
    std::string slug;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const YAML::Node value = grid_values_[k][index[k]];
      SetField(scenario, grid_parts_[k], 0, value);
      params[sweep_.grid_keys[k]] = YamlToJson(value);
      slug += (slug.empty() ? "" : "_") + grid_parts_[k].back() + "-" + SlugOf(value);
    }
    AbsoluteWorldFile(scenario);
    scenario["name"] = sweep_.name + (slug.empty() ? "" : "_" + Sanitize(slug));
    const Scenario parsed = Parse(scenario, slug.empty() ? sweep_.name : slug);
    const std::string group = slug.empty() ? sweep_.name : Sanitize(slug);
    if (!sweep_.split_repeats) {
      AddRun(group, scenario, params, slug, parsed);
      return;
    }
    // A run of one repeat checks the per-repeat bounds that select it; the bounds over all
    // repeats, and whether each selects some, are the group's.
    if (!parsed.expectations.empty()) sweep_.group_expectations[group] = parsed.expectations;
    for (const RepeatSpec& repeat : parsed.repeats) {
      YAML::Node node = YAML::Clone(scenario);
      if (node["expectations"].IsDefined()) {
        const std::string datetime =
            repeat.datetime.substr(0, 10) + "T" + repeat.datetime.substr(11);
        const std::string yaml =
            ExpectationsYaml(ForOneRepeat(parsed.expectations, repeat.label, datetime), 0);
        if (yaml.empty()) {
          node.remove("expectations");
        } else {
          node["expectations"] = YAML::Load(yaml);
        }
      }
      YAML::Node repeats(YAML::NodeType::Map);
      repeats["datetimes"].push_back(repeat.datetime);
      node["repeats"] = repeats;
      const std::string run_slug = slug + (slug.empty() ? "" : "_") + "at-" + repeat.datetime;
      node["name"] = sweep_.name + "_" + Sanitize(run_slug);
      nlohmann::json run_params = params;
      run_params["repeat"] = repeat.datetime;
      AddRun(group, node, run_params, run_slug, Parse(node, run_slug));
    }
  }

  void AddRun(const std::string& group, const YAML::Node& node, nlohmann::json params,
              const std::string& slug, const Scenario& scenario) {
    SweepRun run;
    run.group = group;
    run.params = std::move(params);
    run.scenario_yaml = "# generated by vtrbench sweep from " + sweep_.file + "\n" + Emit(node);
    // The id leaves the expectations out: changed bounds check the same runs anew.
    YAML::Node identity = YAML::Clone(node);
    identity.remove("expectations");
    const std::string readable = Sanitize(slug).substr(0, 80);
    run.id = (readable.empty() ? "run" : readable) + "-" + Hex8(Emit(identity));
    run.teach_id = "teach-" + Hex8(TeachSettingsYaml(scenario));
    run.expectations = scenario.expectations;
    sweep_.runs.push_back(std::move(run));
  }

  /// A point's scenario, validated; errors name the sweep file and the point.
  Scenario Parse(const YAML::Node& node, const std::string& point) const {
    try {
      return ParseScenario(node, base_file_);
    } catch (const InputError& e) {
      // A grid field's fault: name its line in the sweep file (the value came from there).
      const std::string inner = e.what();
      std::string what = inner;  // the message without its "file[:line:col]: " prefix
      if (what.rfind(base_file_, 0) == 0) {
        const std::size_t colon = what.find(": ", base_file_.size());
        if (colon != std::string::npos) what = what.substr(colon + 2);
      }
      for (std::size_t k = 0; k < grid_parts_.size(); ++k) {
        const std::string& top = grid_parts_[k].front();
        if (what.find("'" + sweep_.grid_keys[k] + "'") != std::string::npos ||
            what.find("'" + top + "'") != std::string::npos ||
            what.find("'" + top + ".") != std::string::npos) {
          throw InputError(yaml::Where(file_.string(), grid_key_nodes_[k]) + ": field 'grid." +
                           sweep_.grid_keys[k] + "', run '" + point + "': " + what);
        }
      }
      // Otherwise the base scenario's (its message names its file and line).
      throw InputError(yaml::Where(file_.string(), document_["scenario"]) +
                       ": field 'scenario', run '" + point + "': " + inner);
    }
  }

  const fs::path file_;
  const YAML::Node document_;
  yaml::MapReader root_;
  Sweep sweep_;
  std::string base_file_;
  YAML::Node base_;
  std::vector<std::vector<std::string>> grid_parts_;
  std::vector<YAML::Node> grid_values_;
  std::vector<YAML::Node> grid_key_nodes_;
};

Sweep LoadSweepAtDepth(const fs::path& file, int depth) { return SweepLoader(file, depth).Load(); }

}  // namespace

Sweep LoadSweep(const fs::path& file) { return LoadSweepAtDepth(file, 0); }

Shard ParseShard(const std::string& text, const std::string& option) {
  Shard shard;
  char slash = 0;
  std::stringstream in(text);
  if (!(in >> shard.index >> slash >> shard.count) || slash != '/' || !in.eof() ||
      shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw InputError(option + ": '" + text + "' is not I/N with 0 <= I < N (0-based)");
  }
  return shard;
}

bool InShard(std::size_t run_index, const Shard& shard) {
  return static_cast<int>(run_index % static_cast<std::size_t>(shard.count)) == shard.index;
}

nlohmann::json CollectSweep(const Sweep& sweep, const fs::path& out) {
  nlohmann::json merged = {{"format_version", kSweepFormatVersion},
                           {"vtrbench_version", kVtrbenchVersion},
                           {"name", sweep.name},
                           {"sweep_file", sweep.file},
                           {"grid_keys", sweep.grid_keys},
                           {"split_repeats", sweep.split_repeats},
                           {"share_teach", sweep.share_teach}};
  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json missing = nlohmann::json::array();
  for (const SweepRun& run : sweep.runs) {
    const fs::path dir = out / "runs" / run.id;
    nlohmann::json summary = nullptr;
    if (Finished(dir)) {
      std::ifstream in(dir / "summary.json");
      summary = nlohmann::json::parse(in, nullptr, false);
      if (summary.is_discarded()) {
        throw std::runtime_error((dir / "summary.json").string() + ": not valid JSON");
      }
    } else {
      missing.push_back(run.id);
    }
    runs.push_back({{"id", run.id}, {"params", run.params}, {"summary", summary}});
  }
  merged["complete"] = missing.empty();
  merged["missing"] = missing;
  merged["runs"] = runs;

  // Expectations: each finished run's checks, made anew with this sweep file's bounds, then each
  // finished group's bounds over its repeats.
  bool any = !sweep.group_expectations.empty();
  nlohmann::json failed_runs = nlohmann::json::array();
  std::map<std::string, nlohmann::json> group_repeats;
  std::map<std::string, bool> group_finished;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const nlohmann::json& summary = runs[i].at("summary");
    const std::string& group = sweep.runs[i].group;
    if (!group_finished.contains(group)) group_finished[group] = true;
    if (summary.is_null()) {
      group_finished[group] = false;
      continue;
    }
    for (const auto& repeat : summary.at("repeats")) group_repeats[group].push_back(repeat);
    nlohmann::json& run_summary = runs[i].at("summary");
    run_summary.erase("expectations");
    if (sweep.runs[i].expectations.empty()) continue;
    any = true;
    run_summary["expectations"] =
        ChecksJson(CheckExpectations(sweep.runs[i].expectations, summary.at("repeats")));
    if (!run_summary.at("expectations").at("passed").get<bool>()) {
      failed_runs.push_back(sweep.runs[i].id);
    }
  }
  if (any) {
    nlohmann::json groups = nlohmann::json::array();
    bool passed = failed_runs.empty();
    for (const auto& [group, expectations] : sweep.group_expectations) {
      if (!group_finished[group]) continue;
      std::vector<Check> group_checks = CheckSelections(expectations, group_repeats[group]);
      for (const Check& c : CheckOverall(expectations.overall, group_repeats[group])) {
        group_checks.push_back(c);
      }
      const nlohmann::json checks = ChecksJson(group_checks);
      passed = passed && checks.at("passed").get<bool>();
      groups.push_back(
          {{"group", group}, {"passed", checks.at("passed")}, {"checks", checks.at("checks")}});
    }
    merged["expectations"] = {{"passed", passed}, {"failed_runs", failed_runs}, {"groups", groups}};
  }
  return merged;
}

nlohmann::json MergeSweep(const Sweep& sweep, const fs::path& out) {
  const nlohmann::json merged = CollectSweep(sweep, out);
  fs::create_directories(out);
  WriteFileAtomically(out / "sweep.json", merged.dump(1) + "\n");
  return merged;
}

namespace {

/// The repeat time of a sweep run ("" when the run has none).
std::string RepeatOf(const SweepRun& run) {
  return run.params.contains("repeat") ? run.params.at("repeat").get<std::string>() : "";
}

/// The `--repeat` times chosen, each checked to be one the sweep repeats at.
std::set<std::string> ChosenRepeats(const Sweep& sweep, const std::vector<std::string>& repeats) {
  const std::set<std::string> chosen(repeats.begin(), repeats.end());
  if (!chosen.empty() && !sweep.split_repeats) {
    throw InputError("--repeat: " + sweep.file +
                     " does not split its repeats into runs (split_repeats: true)");
  }
  for (const std::string& repeat : chosen) {
    if (std::ranges::none_of(sweep.runs,
                             [&](const SweepRun& run) { return RepeatOf(run) == repeat; })) {
      throw InputError("--repeat: '" + repeat + "' is not a repeat time of " + sweep.file +
                       " (from '" + RepeatOf(sweep.runs.front()) + "' to '" +
                       RepeatOf(sweep.runs.back()) + "')");
    }
  }
  return chosen;
}

/// out/plan.json: every run's id, parameters and teach (the same bytes on every call).
void WritePlan(const Sweep& sweep, const fs::path& out) {
  nlohmann::json plan = {{"name", sweep.name}, {"grid_keys", sweep.grid_keys}};
  for (const SweepRun& run : sweep.runs) {
    plan["runs"].push_back({{"id", run.id}, {"params", run.params}, {"teach", run.teach_id}});
  }
  WriteFileAtomically(out / "plan.json", plan.dump(1) + "\n");
}

/// Runs a shard's queue of runs as child processes, `jobs` at a time (RunSweep).
class SweepScheduler {
 public:
  SweepScheduler(const Sweep& sweep, const SweepOptions& options, SweepResult& result)
      : sweep_(sweep), options_(options), result_(result), parent_(::getpid()) {
    ::gethostname(host_, sizeof(host_) - 1);
  }

  /// Writes each of this shard's runs' run.yaml and queues those not finished yet.
  void Queue(const std::set<std::string>& chosen) {
    for (std::size_t i = 0; i < sweep_.runs.size(); ++i) {
      if (!InShard(i, options_.shard)) continue;
      if (!chosen.empty() && !chosen.contains(RepeatOf(sweep_.runs[i]))) continue;
      ++result_.in_shard;
      const fs::path dir = RunDir(i);
      fs::create_directories(dir);
      if (!fs::exists(dir / "run.yaml")) {
        WriteFileAtomically(dir / "run.yaml", sweep_.runs[i].scenario_yaml);
      }
      if (Finished(dir)) {
        ++result_.already_finished;
      } else {
        queue_.push_back(i);
      }
    }
    done_ = result_.already_finished;
  }
  std::size_t queued() const { return queue_.size(); }

  /// Starts runs while slots are free, and waits for any child to end, until none is left.
  void Run() {
    while (!queue_.empty() || !active_.empty()) {
      StartWhileFree();
      if (active_.empty()) {
        // Only runs that another process holds are left: wait for it, then look again.
        if (busy_runs_.empty()) break;
        ++result_.busy;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        Requeue();
        continue;
      }
      WaitForChild();
    }
  }

 private:
  struct Active {
    std::size_t run;
    int lock_fd;
    Clock::time_point start;
  };

  fs::path RunDir(std::size_t i) const { return options_.out / "runs" / sweep_.runs[i].id; }
  void Log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }
  void Requeue() {
    for (const std::size_t i : busy_runs_) queue_.push_back(i);
    busy_runs_.clear();
  }

  /// A run whose teach one of this sweep's children is still teaching would only wait for it in
  /// its slot: while a run of another teach (or of a saved one) can take the slot, it stays queued.
  bool BeingTaught(std::size_t run_index) const {
    const std::string& teach_id = sweep_.runs[run_index].teach_id;
    return sweep_.share_teach &&
           std::ranges::any_of(active_,
                               [&](const auto& child) {
                                 return sweep_.runs[child.second.run].teach_id == teach_id;
                               }) &&
           !fs::exists(SavedTeachFile(options_.out / "teaches" / teach_id));
  }

  void StartWhileFree() {
    while (!queue_.empty() && static_cast<int>(active_.size()) < options_.jobs) {
      auto next = std::ranges::find_if(queue_, [&](std::size_t i) { return !BeingTaught(i); });
      if (next == queue_.end()) next = queue_.begin();
      const std::size_t i = *next;
      queue_.erase(next);
      const fs::path dir = RunDir(i);

      // Lock the run; a live process elsewhere holds it: come back to it later.
      const int lock_fd = ::open((dir / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (lock_fd < 0) throw std::runtime_error((dir / "lock").string() + ": cannot open");
      if (::flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(lock_fd);
        busy_runs_.push_back(i);
        continue;
      }
      if (Finished(dir)) {  // finished by another process meanwhile
        ::close(lock_fd);
        ++result_.already_finished;
        ++done_;
        continue;
      }
      Start(i, lock_fd);
    }
  }

  /// The child: dies with the sweep, keeps the lock, writes its output to log.txt.
  void Start(std::size_t i, int lock_fd) {
    const SweepRun& run = sweep_.runs[i];
    const fs::path dir = RunDir(i);
    const std::string executable = options_.executable.string();
    const std::string yaml_path = (dir / "run.yaml").string();
    const std::string out_path = dir.string();
    const std::string log_path = (dir / "log.txt").string();
    const std::string teach_path = (options_.out / "teaches" / run.teach_id).string();
    std::vector<char*> argv = {const_cast<char*>(executable.c_str()), const_cast<char*>("run"),
                               const_cast<char*>(yaml_path.c_str()), const_cast<char*>("--out"),
                               const_cast<char*>(out_path.c_str())};
    if (sweep_.share_teach) {
      argv.push_back(const_cast<char*>("--teach"));
      argv.push_back(const_cast<char*>(teach_path.c_str()));
    }
    argv.push_back(nullptr);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent_) ::_exit(127);
      const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (log_fd >= 0) {
        ::dup2(log_fd, STDOUT_FILENO);
        ::dup2(log_fd, STDERR_FILENO);
      }
      ::fcntl(lock_fd, F_SETFD, 0);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    AppendLine(dir / "attempts.log", "start " + NowUtc() + " host " + host_ + " pid " +
                                         std::to_string(pid) + " shard " +
                                         std::to_string(options_.shard.index) + "/" +
                                         std::to_string(options_.shard.count));
    active_[pid] = {i, lock_fd, Clock::now()};
    Log("started " + run.id + " (pid " + std::to_string(pid) + ")");
  }

  /// Waits for a child to end and records how it went, with its peak resident size.
  void WaitForChild() {
    int status = 0;
    struct rusage usage {};
    const pid_t pid = ::wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) return;
      throw std::runtime_error(std::string("wait4: ") + std::strerror(errno));
    }
    const auto it = active_.find(pid);
    if (it == active_.end()) return;
    const Active ended = it->second;
    active_.erase(it);
    ::close(ended.lock_fd);
    const SweepRun& run = sweep_.runs[ended.run];
    const fs::path dir = RunDir(ended.run);
    const double wall_s = std::chrono::duration<double>(Clock::now() - ended.start).count();
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const long peak_rss_mb = usage.ru_maxrss / 1024;  // Linux reports kilobytes
    AppendLine(dir / "attempts.log", "end " + NowUtc() + " exit " + std::to_string(code) +
                                         " peak_rss_mb " + std::to_string(peak_rss_mb));
    char seconds[64];
    std::snprintf(seconds, sizeof(seconds), "%.0f s, peak RSS %ld MB", wall_s, peak_rss_mb);
    // Exit 3: the run finished, and an expectation it sets failed (its summary says which).
    if ((code == 0 || code == 3) && Finished(dir)) {
      ++result_.ran;
      ++done_;
      Log("[" + std::to_string(done_) + "/" + std::to_string(result_.in_shard) + "] finished " +
          run.id + " in " + seconds + ": " + Outcome(dir));
    } else {
      result_.failed.push_back(run.id);
      Log("FAILED " + run.id + " (exit " + std::to_string(code) + ", see " +
          (dir / "log.txt").string() + ")");
    }
    Requeue();
  }

  const Sweep& sweep_;
  const SweepOptions& options_;
  SweepResult& result_;
  const pid_t parent_;
  char host_[256] = "?";
  std::deque<std::size_t> queue_;
  std::map<pid_t, Active> active_;
  std::vector<std::size_t> busy_runs_;
  int done_ = 0;
};

}  // namespace

SweepResult RunSweep(const Sweep& sweep, const SweepOptions& given) {
  // Children get absolute paths (the runner's world files resolve relative to them).
  SweepOptions options = given;
  options.out = fs::absolute(given.out).lexically_normal();
  SweepResult result;
  result.runs = static_cast<int>(sweep.runs.size());
  RemoveStrayTemporaries(options.out);  // of runs killed before their rename
  const std::set<std::string> chosen = ChosenRepeats(sweep, options.repeats);
  fs::create_directories(options.out / "runs");
  WritePlan(sweep, options.out);

  SweepScheduler scheduler(sweep, options, result);
  scheduler.Queue(chosen);
  if (options.log) {
    options.log("sweep " + sweep.name + ": " + std::to_string(result.runs) + " runs; shard " +
                std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count) +
                (chosen.empty() ? ""
                                : ", " + std::to_string(chosen.size()) +
                                      (chosen.size() == 1 ? " repeat time" : " repeat times")) +
                ": " + std::to_string(result.in_shard) + " runs, " +
                std::to_string(result.already_finished) + " finished, " +
                std::to_string(scheduler.queued()) + " to run, " + std::to_string(options.jobs) +
                " at a time");
  }
  scheduler.Run();

  // Merge when the whole sweep (every shard) is finished.
  bool all = true;
  for (const SweepRun& run : sweep.runs) all = all && Finished(options.out / "runs" / run.id);
  if (all) {
    MergeSweep(sweep, options.out);
    result.merged = true;
  }
  return result;
}

}  // namespace vtrb::scenarios
