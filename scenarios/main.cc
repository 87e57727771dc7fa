// vtrbench: the command-line interface. Parses arguments, calls the library, maps outcomes to exit
// codes: 0 ran (and every expectation held), 3 ran and an expectation failed (or `diff` found a
// regression), 2 bad input (one line "error: ..."), 1 internal error.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "localization/features/extractor_factory.h"
#include "localization/learned/dataset.h"
#include "localization/learned/learned_extractor.h"
#include "localization/learned/trainer.h"
#include "robot/util/allocator.h"
#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"
#include "scenarios/bench.h"
#include "scenarios/compare.h"
#include "scenarios/dataset.h"
#include "scenarios/diff.h"
#include "scenarios/expectations.h"
#include "scenarios/render_job.h"
#include "scenarios/report_job.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"
#include "scenarios/sweep.h"
#include "scenarios/train_job.h"
#include "scenarios/version.h"
#include "scenarios/world_job.h"
#include "sim/scene_lighting.h"
#include "sim/sun.h"

namespace {

/// Splits "a,b,c" into its parts.
std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  return parts;
}

/// Parses "WxH".
std::pair<int, int> ParseSize(const std::string& text) {
  int width = 0;
  int height = 0;
  char x = 0;
  std::stringstream in(text);
  if (!(in >> width >> x >> height) || x != 'x' || !in.eof() || width < 16 || height < 16 ||
      width > 4096 || height > 4096) {
    throw vtrb::InputError("--size: '" + text + "' is not WxH with sides in [16, 4096]");
  }
  return {width, height};
}

/// Parses a fog density per metre in [0, 1].
double ParseFogDensity(const std::string& text) {
  double density = -1.0;
  std::stringstream in(text);
  if (!(in >> density) || !in.eof() || !(density >= 0.0 && density <= 1.0)) {
    throw vtrb::InputError("--fog: '" + text + "' is not auto or a density in [0, 1] per metre");
  }
  return density;
}

/// A progress reporter: a redrawn bar on a terminal, a plain line per status change otherwise.
std::function<void(double, const std::string&)> MakeProgress() {
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  auto last_status = std::make_shared<std::string>();
  auto last_percent = std::make_shared<int>(-1);
  return [=](double fraction, const std::string& status) {
    const int percent = static_cast<int>(fraction * 100.0);
    if (terminal) {
      if (percent == *last_percent && status == *last_status) return;
      const int filled = percent * 30 / 100;
      std::cerr << "\r[" << std::string(filled, '#') << std::string(30 - filled, '.') << "] "
                << percent << "% " << status << "        " << std::flush;
      if (fraction >= 1.0) std::cerr << "\n";
    } else if (status != *last_status) {
      std::cerr << percent << "% " << status << "\n";
    }
    *last_percent = percent;
    *last_status = status;
  };
}

/// Prints one line per repeat of a run's summary.
void PrintSummary(const nlohmann::json& summary) {
  std::printf("%-12s %-6s %-10s %8s %8s %8s %9s %8s %8s\n", "repeat", "feat", "autonomous",
              "dist_m", "rmse_m", "max_m", "failures", "inl_med", "wall_s");
  for (const auto& r : summary.at("repeats")) {
    std::printf("%-12s %-6s %-10s %8.1f %8.3f %8.3f %4d/%-4d %8.0f %8.0f\n",
                r.at("label").get<std::string>().c_str(),
                r.at("features").get<std::string>().c_str(),
                r.at("autonomous").get<bool>() ? "yes" : "NO", r.at("distance_m").get<double>(),
                r.at("rmse_m").get<double>(), r.at("max_error_m").get<double>(),
                r.at("localization_failures").get<int>(), r.at("localization_attempts").get<int>(),
                r.at("inliers").at("median").get<double>(), r.at("wall_s").get<double>());
  }
}

/// Exit code of a run or sweep that ran and failed an expectation.
constexpr int kExpectationFailed = 3;

/// Where a run or sweep writes its reports for CI pages (empty: not written).
struct CiReports {
  std::string junit;
  std::string summary_md;

  void AddOptions(CLI::App* command) {
    command->add_option("--junit", junit,
                        "Write JUnit XML: a test case per repeat and expectation");
    command->add_option("--summary-md", summary_md,
                        "Write a Markdown table of the repeats (for a CI job's summary page)");
  }

  void Write(const std::vector<vtrb::scenarios::JunitSuite>& suites,
             const std::vector<std::pair<std::string, nlohmann::json>>& summaries,
             const std::vector<std::pair<std::string, nlohmann::json>>& more_checks = {}) const {
    for (const std::string& file : {junit, summary_md}) {
      const std::filesystem::path folder = std::filesystem::path(file).parent_path();
      if (!file.empty() && !folder.empty()) std::filesystem::create_directories(folder);
    }
    if (!junit.empty()) {
      vtrb::WriteFileAtomically(junit, vtrb::scenarios::JunitXml(suites));
      std::cout << "wrote " << junit << "\n";
    }
    if (!summary_md.empty()) {
      vtrb::WriteFileAtomically(summary_md,
                                vtrb::scenarios::SummaryMarkdown(summaries, more_checks));
      std::cout << "wrote " << summary_md << "\n";
    }
  }
};

/// A test suite of the checks in `expectations` (ChecksJson, or null: none).
vtrb::scenarios::JunitSuite SuiteOf(const std::string& name, double time_s,
                                    const nlohmann::json& expectations) {
  vtrb::scenarios::JunitSuite suite{.name = name, .time_s = time_s};
  if (!expectations.is_null()) suite.checks = expectations.at("checks");
  return suite;
}

/// Prints the failed checks of `expectations` (ChecksJson) to stderr; returns whether all passed.
bool ReportChecks(const std::string& run, const nlohmann::json& expectations) {
  for (const auto& check : expectations.at("checks")) {
    if (check.at("passed").get<bool>()) continue;
    std::cerr << "expectation failed: " << run << (run.empty() ? "" : ", ")
              << check.at("repeat").get<std::string>() << ", "
              << check.at("name").get<std::string>() << ": " << check.at("text").get<std::string>()
              << "\n";
  }
  return expectations.at("passed").get<bool>();
}

/// A subcommand: it adds itself and its options to the CLI (which writes into its members, so it
/// stays where it was made), and runs when it is the one given.
class Command {
 public:
  Command(CLI::App& root, const char* name, const char* description)
      : app_(root.add_subcommand(name, description)) {}
  virtual ~Command() = default;
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;

  bool parsed() const { return app_->parsed(); }
  /// Runs the command; returns the exit code.
  virtual int Run() = 0;

 protected:
  CLI::App* app_;
};

class RenderCommand final : public Command {
 public:
  explicit RenderCommand(CLI::App& root)
      : Command(root, "render", "Render the stereo camera at times of day") {
    app_->add_option("--scene", render_.scene, "World name or world YAML file")->required();
    app_->add_option("--date", render_.date, "Local date YYYY-MM-DD")->capture_default_str();
    app_->add_option("--time", times_, "Local times HH:MM[,HH:MM...]")->required();
    app_->add_option("--at", render_.at_m,
                     "Distance along the route, metres (default: facing most nearly west)");
    app_->add_option("--out", out_, "Output directory")->required();
    app_->add_option("--headlights", headlights_, "auto (below the sun elevation), on or off")
        ->capture_default_str();
    app_->add_option("--fog", fog_, "Fog density per metre, or auto (pre-dawn fog rule)")
        ->capture_default_str();
    app_->add_option("--noise-seed", render_.camera.noise_seed, "Seed of the sensor noise")
        ->capture_default_str();
    app_->add_option("--effects", effects_, "Camera flare and noise: on or off")
        ->capture_default_str();
    app_->add_option("--renderer", renderer_, "hdr (per-pixel HDR radiance) or mujoco")
        ->capture_default_str();
  }

  int Run() override {
    render_.times = SplitCommas(times_);
    render_.out = out_;
    render_.lighting.headlights = vtrb::sim::ParseHeadlightMode(headlights_, "--headlights");
    if (fog_ != "auto") render_.lighting.fog_density_per_m = ParseFogDensity(fog_);
    if (effects_ != "on" && effects_ != "off") {
      throw vtrb::InputError("--effects: '" + effects_ + "' is not on or off");
    }
    render_.camera.effects = effects_ == "on";
    render_.camera.renderer = vtrb::sim::ParseRendererKind(renderer_, "--renderer");
    const auto result = vtrb::scenarios::RunRender(render_);
    for (const auto& dir : result.image_dirs)
      std::cout << "wrote " << dir.string() << "/{left,right}.png\n";
    std::cout << "wrote " << result.contact_sheet.string() << "\n"
              << "at " << result.at_m << " m along the route\n"
              << "renderer: " << result.gl_renderer << ", " << result.mean_render_ms
              << " ms per stereo pair, effects " << result.mean_effects_ms << " ms\n";
    return 0;
  }

 private:
  vtrb::scenarios::RenderRequest render_;
  std::string times_;
  std::string out_;
  std::string headlights_ = "auto";
  std::string fog_ = "auto";
  std::string effects_ = "on";
  std::string renderer_{vtrb::sim::RendererName(vtrb::sim::kDefaultRenderer)};
};

class SunCommand final : public Command {
 public:
  explicit SunCommand(CLI::App& root)
      : Command(root, "sun", "Sun elevation and azimuth at a place and time") {
    app_->add_option("--lat", where_.latitude_deg, "Latitude, degrees north")->required();
    app_->add_option("--lon", where_.longitude_deg, "Longitude, degrees east")->required();
    app_->add_option("--utc-offset", where_.utc_offset_h, "Local clock minus UTC, hours")
        ->required();
    app_->add_option("--datetime", datetime_, "Local \"YYYY-MM-DD HH:MM\"")->required();
  }

  int Run() override {
    try {
      const vtrb::sim::LocalDateTime when = vtrb::sim::ParseLocalDateTime(datetime_);
      const vtrb::sim::SunPosition sun = vtrb::sim::ComputeSunPosition(where_, when);
      std::cout << nlohmann::json{{"elevation_deg", sun.elevation_deg},
                                  {"azimuth_deg", sun.azimuth_deg}}
                       .dump()
                << "\n";
    } catch (const std::invalid_argument& e) {
      throw vtrb::InputError(e.what());
    }
    return 0;
  }

 private:
  vtrb::sim::GeoLocation where_{};
  std::string datetime_;
};

class BenchCommand final : public Command {
 public:
  explicit BenchCommand(CLI::App& root)
      : Command(root, "bench", "Median milliseconds per stage on this machine") {
    app_->add_option("--scene", bench_.scene, "World name or file")->capture_default_str();
    app_->add_option("--features", bench_.features, vtrb::localization::kFeatureKinds)
        ->capture_default_str();
    app_->add_option("--model", bench_.model, "Feature model file (learned or torchscript)");
    app_->add_option("--max-features", bench_.max_features, "Strongest keypoints kept")
        ->capture_default_str();
    app_->add_option("--size", size_, "Image size WxH")->capture_default_str();
    app_->add_option("--frames", bench_.frames, "Stereo pairs to time")->capture_default_str();
    app_->add_option("--renderer", renderer_, "hdr or mujoco")->capture_default_str();
    app_->add_option("--learned-input-divisor", bench_.learned.input_divisor,
                     "Learned network's input divisor: 0 (the model's), 1 or 2")
        ->capture_default_str();
    app_->add_option("--learned-keypoint-window", bench_.learned.keypoint_window,
                     "Learned keypoint window: 16, 8, 4 or 2")
        ->capture_default_str();
  }

  int Run() override {
    std::tie(bench_.width, bench_.height) = ParseSize(size_);
    bench_.renderer = vtrb::sim::ParseRendererKind(renderer_, "--renderer");
    bench_.work_dir =
        std::filesystem::temp_directory_path() / ("vtrbench_bench_" + std::to_string(::getpid()));
    const auto figures = vtrb::scenarios::RunBench(bench_);
    std::filesystem::remove_all(bench_.work_dir);
    std::cout << nlohmann::json(figures).dump() << "\n";
    return 0;
  }

 private:
  vtrb::scenarios::BenchRequest bench_;
  std::string size_ = "512x384";
  std::string renderer_{vtrb::sim::RendererName(vtrb::sim::kDefaultRenderer)};
};

class RunCommand final : public Command {
 public:
  explicit RunCommand(CLI::App& root)
      : Command(root, "run", "Teach a route once, then repeat it at each condition, closed loop") {
    app_->add_option("scenario", scenario_file_, "Scenario YAML file")->required();
    app_->add_option("--out", out_, "Output directory")->required();
    app_->add_flag("--oracle", oracle_,
                   "Hand the controller the ground-truth pose (isolates the controller)");
    app_->add_option("--teach", teach_dir_,
                     "Teach folder to share between runs: load the teach saved there, or teach "
                     "and save it there");
    reports_.AddOptions(app_);
  }

  int Run() override {
    const vtrb::scenarios::Scenario scenario = vtrb::scenarios::LoadScenario(scenario_file_);
    vtrb::scenarios::RunOptions options{.out = out_, .oracle = oracle_, .teach_dir = teach_dir_};
    options.progress = MakeProgress();
    const auto summary = vtrb::scenarios::RunScenario(scenario, options);
    PrintSummary(summary);
    if (summary.at("teach").at("loaded").get<bool>()) {
      std::cout << "the teach was loaded from "
                << (teach_dir_.empty() ? (std::filesystem::path(out_) / "teach").string()
                                       : teach_dir_)
                << "\n";
    }
    std::cout << "wrote " << (std::filesystem::path(out_) / "summary.json").string() << "\n";
    const nlohmann::json expectations = summary.value("expectations", nlohmann::json());
    reports_.Write({SuiteOf(scenario.name, summary.at("wall_s").get<double>(), expectations)},
                   {{scenario.name, summary}});
    if (!expectations.is_null() && !ReportChecks("", expectations)) return kExpectationFailed;
    return 0;
  }

 private:
  std::string scenario_file_;
  std::string out_;
  bool oracle_ = false;
  std::string teach_dir_;
  CiReports reports_;
};

class CompareCommand final : public Command {
 public:
  explicit CompareCommand(CLI::App& root)
      : Command(root, "compare",
                "Offline feature comparison: localize repeat conditions against teach maps") {
    app_->add_option("comparison", file_, "Comparison YAML file")->required();
    app_->add_option("--out", out_, "Output directory")->required();
    app_->add_option("--renderer", renderer_, "hdr or mujoco, in place of the file's renderer");
  }

  int Run() override {
    auto comparison = vtrb::scenarios::LoadComparison(file_);
    if (!renderer_.empty()) {
      comparison.renderer = vtrb::sim::ParseRendererKind(renderer_, "--renderer");
    }
    const auto result = vtrb::scenarios::RunComparison(comparison, out_, MakeProgress());
    std::cout << result.at("features").dump(1) << "\n"
              << "wrote " << (std::filesystem::path(out_) / "compare.json").string() << "\n";
    return 0;
  }

 private:
  std::string file_;
  std::string out_;
  std::string renderer_;
};

class TrainCommand final : public Command {
 public:
  explicit TrainCommand(CLI::App& root)
      : Command(root, "train",
                "Train the learned features on a dataset (resumes from DIR/checkpoint.pt)") {
    app_->add_option("train", file_, "Training YAML file")->required();
    app_->add_option("--data", data_, "Dataset directory (vtrbench dataset)")->required();
    app_->add_option("--out", out_, "Output directory")->required();
  }

  int Run() override {
    const auto config = vtrb::scenarios::LoadTrainConfig(file_);
    std::filesystem::create_directories(out_);
    vtrb::WriteFileAtomically(std::filesystem::path(out_) / "train.yaml",
                              vtrb::scenarios::TrainConfigYaml(config));
    const auto result = vtrb::localization::learned::Train(config, data_, out_, MakeProgress());
    std::cout << nlohmann::json{{"epochs", result.epochs_run},
                                {"best_epoch", result.best_epoch},
                                {"best_validation_loss", result.best_validation_loss},
                                {"resumed", result.resumed},
                                {"loss_changed", result.loss_changed},
                                {"initialised_from", result.initialised_from},
                                {"stopped_early", result.stopped_early},
                                {"device", result.device}}
                     .dump()
              << "\n"
              << "wrote " << result.model.string() << "\n";
    return 0;
  }

 private:
  std::string file_;
  std::string data_;
  std::string out_;
};

class EvaluateCommand final : public Command {
 public:
  explicit EvaluateCommand(CLI::App& root)
      : Command(root, "evaluate",
                "A learned model's validation figures on a dataset, by lighting against day") {
    app_->add_option("train", file_, "Training YAML file (crops, batch, validation subset, losses)")
        ->required();
    app_->add_option("--data", data_, "Dataset directory (vtrbench dataset)")->required();
    app_->add_option("--model", model_, "vtrbench model file")->required();
  }

  int Run() override {
    namespace learned = vtrb::localization::learned;
    const learned::EpochRecord r =
        learned::EvaluateModel(vtrb::scenarios::LoadTrainConfig(file_), data_, model_);
    nlohmann::json by_lighting;
    for (int l = 0; l < learned::kLightings; ++l) {
      const learned::LightingRecord& f = r.by_lighting[l];
      by_lighting[learned::LightingName(static_cast<learned::Lighting>(l))] = {
          {"pairs", f.pairs},
          {"translation_m", f.translation_m},
          {"yaw_deg", f.yaw_deg},
          {"verified_matches", f.verified_matches}};
    }
    std::cout << nlohmann::json{{"validation_loss", r.validation_loss},
                                {"translation_m", r.validation_translation_m},
                                {"yaw_deg", r.validation_yaw_deg},
                                {"matches", r.validation_matches},
                                {"verified_matches", r.validation_verified_matches},
                                {"by_lighting", by_lighting}}
                     .dump(1)
              << "\n";
    return 0;
  }

 private:
  std::string file_;
  std::string data_;
  std::string model_;
};

class ExportModelCommand final : public Command {
 public:
  explicit ExportModelCommand(CLI::App& root)
      : Command(root, "export-model",
                "Write a learned model as a TorchScript module that VT&R3 loads") {
    app_->add_option("model", model_,
                     "vtrbench model file, or the paper's published weights (.pth)")
        ->required();
    app_->add_option("--out", out_, "TorchScript file to write (.pt)")->required();
  }

  int Run() override {
    vtrb::localization::ExportLearnedModel(model_, out_);
    std::cout << "wrote " << out_ << "\n";
    return 0;
  }

 private:
  std::string model_;
  std::string out_;
};

class DatasetCommand final : public Command {
 public:
  explicit DatasetCommand(CLI::App& root)
      : Command(root, "dataset",
                "Training pairs from the simulator across lighting, with ground-truth poses") {
    app_->add_option("dataset", file_, "Dataset YAML file")->required();
    app_->add_option("--out", out_, "Output directory")->required();
  }

  int Run() override {
    const auto dataset = vtrb::scenarios::LoadDatasetConfig(file_);
    const auto result = vtrb::scenarios::GenerateDataset(dataset, out_, MakeProgress());
    std::cout << nlohmann::json{{"frames", result.frames},
                                {"train_pairs", result.train_pairs},
                                {"validation_pairs", result.validation_pairs},
                                {"wall_s", result.wall_s},
                                {"mean_frame_ms", result.mean_frame_ms},
                                {"bytes", result.bytes}}
                     .dump()
              << "\n"
              << "wrote " << (std::filesystem::path(out_) / "dataset.json").string() << "\n";
    return 0;
  }

 private:
  std::string file_;
  std::string out_;
};

class WorldCommand final : public Command {
 public:
  explicit WorldCommand(CLI::App& root)
      : Command(root, "world",
                "Generate a world, check that its route is drivable, and draw its map") {
    app_->add_option("--scene", world_.scene, "World name or world YAML file")->required();
    app_->add_option("--seed", seed_, "Seed overriding the description's")
        ->check(CLI::NonNegativeNumber);
    app_->add_option("--out", out_, "Output directory")->required();
  }

  int Run() override {
    world_.out = out_;
    if (seed_ >= 0) world_.seed = static_cast<std::uint64_t>(seed_);
    std::cout << vtrb::scenarios::RunWorld(world_).dump(2) << "\n";
    return 0;
  }

 private:
  vtrb::scenarios::WorldRequest world_;
  std::string out_;
  std::int64_t seed_ = -1;
};

class SweepCommand final : public Command {
 public:
  explicit SweepCommand(CLI::App& root)
      : Command(root, "sweep",
                "Run a scenario over grids of its fields, in parallel processes and shards") {
    app_->add_option("sweep", file_, "Sweep YAML file")->required();
    app_->add_option("--out", out_, "Output directory")->required();
    app_->add_option("--jobs", jobs_, "Runs at a time, one process each")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    app_->add_option("--shard", shard_, "Run only shard I of N (0-based: runs i % N == I)")
        ->capture_default_str();
    CLI::Option* repeat_option =
        app_->add_option("--repeat", repeats_,
                         "Run only the runs of this repeat time, as the sweep writes it "
                         "(repeatable; sweeps with split_repeats)")
            ->allow_extra_args(false);
    app_->add_flag("--merge", merge_,
                   "Only merge the finished runs into DIR/sweep.json (runs nothing)")
        ->excludes(repeat_option);
    reports_.AddOptions(app_);
  }

  int Run() override {
    const vtrb::scenarios::Sweep sweep = vtrb::scenarios::LoadSweep(file_);
    if (merge_) {
      const nlohmann::json merged = vtrb::scenarios::MergeSweep(sweep, out_);
      std::cout << "merged " << sweep.runs.size() - merged.at("missing").size() << " of "
                << sweep.runs.size() << " runs"
                << (merged.at("complete").get<bool>() ? "" : " (incomplete)") << "\nwrote "
                << (std::filesystem::path(out_) / "sweep.json").string() << "\n";
      return Report(sweep, [](std::size_t) { return true; });
    }
    vtrb::scenarios::SweepOptions options{
        .out = out_,
        .jobs = jobs_,
        .shard = vtrb::scenarios::ParseShard(shard_),
        .repeats = repeats_,
        .executable = std::filesystem::read_symlink("/proc/self/exe"),
        .log = [](const std::string& line) { std::cerr << line << std::endl; }};
    const auto result = vtrb::scenarios::RunSweep(sweep, options);
    std::cout << "ran " << result.ran << ", skipped " << result.already_finished
              << " finished, failed " << result.failed.size() << " (this shard: " << result.in_shard
              << " of " << result.runs << " runs)\n";
    if (result.merged) {
      std::cout << "wrote " << (std::filesystem::path(out_) / "sweep.json").string() << "\n";
    }
    const vtrb::scenarios::Shard shard = options.shard;
    const int outcome =
        Report(sweep, [&](std::size_t i) { return vtrb::scenarios::InShard(i, shard); });
    if (!result.failed.empty()) {
      std::cerr << "error: " << result.failed.size() << " runs failed, first "
                << result.failed.front() << " (see its log.txt)\n";
      return 1;
    }
    return outcome;
  }

 private:
  /// Reports of the finished runs that `counts` takes (this shard's) and of the finished groups;
  /// exit 3 when one of them failed an expectation.
  int Report(const vtrb::scenarios::Sweep& sweep, const std::function<bool(std::size_t)>& counts) {
    const nlohmann::json collected = vtrb::scenarios::CollectSweep(sweep, out_);
    std::vector<vtrb::scenarios::JunitSuite> suites;
    std::vector<std::pair<std::string, nlohmann::json>> summaries;
    bool passed = true;
    for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
      const nlohmann::json& summary = collected.at("runs")[i].at("summary");
      if (summary.is_null() || !counts(i)) continue;
      const nlohmann::json expectations = summary.value("expectations", nlohmann::json());
      suites.push_back(SuiteOf(sweep.runs[i].id, summary.at("wall_s").get<double>(), expectations));
      summaries.emplace_back(sweep.runs[i].id, summary);
      if (!expectations.is_null()) passed = ReportChecks(sweep.runs[i].id, expectations) && passed;
    }
    std::vector<std::pair<std::string, nlohmann::json>> group_checks;
    if (collected.contains("expectations")) {
      for (const auto& group : collected.at("expectations").at("groups")) {
        const std::string name = group.at("group").get<std::string>() + " (all repeats)";
        suites.push_back(SuiteOf(name, 0.0, group));
        group_checks.emplace_back(name, group);
        passed = ReportChecks(name, group) && passed;
      }
    }
    reports_.Write(suites, summaries, group_checks);
    return passed ? 0 : kExpectationFailed;
  }

  std::string file_;
  std::string out_;
  int jobs_ = 1;
  std::string shard_ = "0/1";
  bool merge_ = false;
  std::vector<std::string> repeats_;
  CiReports reports_;
};

class DiffCommand final : public Command {
 public:
  explicit DiffCommand(CLI::App& root)
      : Command(root, "diff",
                "Compare run or sweep results with a baseline's; exit 3 on a regression") {
    app_->add_option("base", base_, "Baseline output directory (run or sweep)")->required();
    app_->add_option("new", new_, "New output directory (run or sweep)")->required();
    app_->add_option("--tolerance", tolerances_,
                     "METRIC=VALUE (absolute) or METRIC=VALUE% (relative to the baseline); "
                     "repeatable, overrides the scenario's expectations.regression")
        ->allow_extra_args(false);
  }

  int Run() override {
    std::map<std::string, vtrb::scenarios::Tolerance> overrides;
    for (const std::string& text : tolerances_) {
      auto [metric, tolerance] = vtrb::scenarios::ParseTolerance(text);
      overrides.insert_or_assign(metric, tolerance);
    }
    const auto diff = vtrb::scenarios::DiffResults(base_, new_, overrides);
    std::cout << vtrb::scenarios::DiffTable(diff);
    return diff.regressions > 0 ? kExpectationFailed : 0;
  }

 private:
  std::string base_;
  std::string new_;
  std::vector<std::string> tolerances_;
};

class ReportCommand final : public Command {
 public:
  explicit ReportCommand(CLI::App& root)
      : Command(root, "report",
                "Self-contained HTML report (and PNG plots) of a run, a sweep or a comparison") {
    app_->add_option("results", report_.results, "Output directory of run, sweep or compare")
        ->required();
    app_->add_option("--out", report_.out_html, "HTML file (default RESULTS/report.html)");
  }

  int Run() override {
    const auto result = vtrb::scenarios::RunReport(report_);
    for (const auto& png : result.figures) std::cout << "wrote " << png.string() << "\n";
    std::cout << "wrote " << result.html.string() << "\n";
    return 0;
  }

 private:
  vtrb::scenarios::ReportRequest report_;
};

int Main(int argc, char** argv) {
  CLI::App app{"vtrbench: closed-loop simulation bench for visual teach and repeat"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vtrbench ") + vtrb::scenarios::kVtrbenchVersion);
  // In the order `--help` lists them.
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(std::make_unique<RenderCommand>(app));
  commands.push_back(std::make_unique<SunCommand>(app));
  commands.push_back(std::make_unique<BenchCommand>(app));
  commands.push_back(std::make_unique<RunCommand>(app));
  commands.push_back(std::make_unique<CompareCommand>(app));
  commands.push_back(std::make_unique<TrainCommand>(app));
  commands.push_back(std::make_unique<EvaluateCommand>(app));
  commands.push_back(std::make_unique<ExportModelCommand>(app));
  commands.push_back(std::make_unique<DatasetCommand>(app));
  commands.push_back(std::make_unique<WorldCommand>(app));
  commands.push_back(std::make_unique<SweepCommand>(app));
  commands.push_back(std::make_unique<DiffCommand>(app));
  commands.push_back(std::make_unique<ReportCommand>(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  for (const std::unique_ptr<Command>& command : commands) {
    if (command->parsed()) return command->Run();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  vtrb::RetainFreedMemory();
  try {
    return Main(argc, argv);
  } catch (const vtrb::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
}
