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
#include "localization/learned/learned_extractor.h"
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

int Main(int argc, char** argv) {
  CLI::App app{"vtrbench: closed-loop simulation bench for visual teach and repeat"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vtrbench ") + vtrb::scenarios::kVtrbenchVersion);

  // render
  vtrb::scenarios::RenderRequest render;
  std::string times;
  std::string out;
  CLI::App* render_cmd = app.add_subcommand("render", "Render the stereo camera at times of day");
  render_cmd->add_option("--scene", render.scene, "World name or world YAML file")->required();
  render_cmd->add_option("--date", render.date, "Local date YYYY-MM-DD")->capture_default_str();
  render_cmd->add_option("--time", times, "Local times HH:MM[,HH:MM...]")->required();
  render_cmd->add_option("--at", render.at_m,
                         "Distance along the route, metres (default: facing most nearly west)");
  render_cmd->add_option("--out", out, "Output directory")->required();
  std::string headlights = "auto";
  std::string fog = "auto";
  std::string effects = "on";
  render_cmd->add_option("--headlights", headlights, "auto (below the sun elevation), on or off")
      ->capture_default_str();
  render_cmd->add_option("--fog", fog, "Fog density per metre, or auto (pre-dawn fog rule)")
      ->capture_default_str();
  std::string renderer(vtrb::sim::RendererName(vtrb::sim::kDefaultRenderer));
  render_cmd->add_option("--noise-seed", render.camera.noise_seed, "Seed of the sensor noise")
      ->capture_default_str();
  render_cmd->add_option("--effects", effects, "Camera flare and noise: on or off")
      ->capture_default_str();
  render_cmd->add_option("--renderer", renderer, "hdr (per-pixel HDR radiance) or mujoco")
      ->capture_default_str();

  // sun
  vtrb::sim::GeoLocation where{};
  std::string datetime;
  CLI::App* sun_cmd = app.add_subcommand("sun", "Sun elevation and azimuth at a place and time");
  sun_cmd->add_option("--lat", where.latitude_deg, "Latitude, degrees north")->required();
  sun_cmd->add_option("--lon", where.longitude_deg, "Longitude, degrees east")->required();
  sun_cmd->add_option("--utc-offset", where.utc_offset_h, "Local clock minus UTC, hours")
      ->required();
  sun_cmd->add_option("--datetime", datetime, "Local \"YYYY-MM-DD HH:MM\"")->required();

  // bench
  vtrb::scenarios::BenchRequest bench;
  std::string size = "512x384";
  CLI::App* bench_cmd =
      app.add_subcommand("bench", "Median milliseconds per stage on this machine");
  bench_cmd->add_option("--scene", bench.scene, "World name or file")->capture_default_str();
  bench_cmd->add_option("--features", bench.features, vtrb::localization::kFeatureKinds)
      ->capture_default_str();
  bench_cmd->add_option("--model", bench.model, "Feature model file (learned or torchscript)");
  bench_cmd->add_option("--max-features", bench.max_features, "Strongest keypoints kept")
      ->capture_default_str();
  bench_cmd->add_option("--size", size, "Image size WxH")->capture_default_str();
  bench_cmd->add_option("--frames", bench.frames, "Stereo pairs to time")->capture_default_str();
  std::string bench_renderer(vtrb::sim::RendererName(vtrb::sim::kDefaultRenderer));
  bench_cmd->add_option("--renderer", bench_renderer, "hdr or mujoco")->capture_default_str();
  bench_cmd
      ->add_option("--learned-input-divisor", bench.learned_input_divisor,
                   "Learned network's input divisor: 0 (the model's), 1 or 2")
      ->capture_default_str();
  bench_cmd
      ->add_option("--learned-keypoint-window", bench.learned_keypoint_window,
                   "Learned keypoint window: 16, 8, 4 or 2")
      ->capture_default_str();

  // run
  std::string scenario_file;
  std::string run_out;
  bool oracle = false;
  std::string teach_dir;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Teach a route once, then repeat it at each condition, closed loop");
  run_cmd->add_option("scenario", scenario_file, "Scenario YAML file")->required();
  run_cmd->add_option("--out", run_out, "Output directory")->required();
  run_cmd->add_flag("--oracle", oracle,
                    "Hand the controller the ground-truth pose (isolates the controller)");
  run_cmd->add_option("--teach", teach_dir,
                      "Teach folder to share between runs: load the teach saved there, or teach "
                      "and save it there");
  CiReports run_reports;
  run_reports.AddOptions(run_cmd);

  // compare
  std::string compare_file;
  std::string compare_out;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "Offline feature comparison: localize repeat conditions against teach maps");
  compare_cmd->add_option("comparison", compare_file, "Comparison YAML file")->required();
  compare_cmd->add_option("--out", compare_out, "Output directory")->required();
  std::string compare_renderer;
  compare_cmd->add_option("--renderer", compare_renderer,
                          "hdr or mujoco, in place of the file's renderer");

  // train
  std::string train_file;
  std::string train_data;
  std::string train_out;
  CLI::App* train_cmd = app.add_subcommand(
      "train", "Train the learned features on a dataset (resumes from DIR/checkpoint.pt)");
  train_cmd->add_option("train", train_file, "Training YAML file")->required();
  train_cmd->add_option("--data", train_data, "Dataset directory (vtrbench dataset)")->required();
  train_cmd->add_option("--out", train_out, "Output directory")->required();

  // export-model
  std::string export_model;
  std::string export_out;
  CLI::App* export_cmd = app.add_subcommand(
      "export-model", "Write a learned model as a TorchScript module that VT&R3 loads");
  export_cmd
      ->add_option("model", export_model,
                   "vtrbench model file, or the paper's published weights (.pth)")
      ->required();
  export_cmd->add_option("--out", export_out, "TorchScript file to write (.pt)")->required();

  // dataset
  std::string dataset_file;
  std::string dataset_out;
  CLI::App* dataset_cmd = app.add_subcommand(
      "dataset", "Training pairs from the simulator across lighting, with ground-truth poses");
  dataset_cmd->add_option("dataset", dataset_file, "Dataset YAML file")->required();
  dataset_cmd->add_option("--out", dataset_out, "Output directory")->required();

  // world
  vtrb::scenarios::WorldRequest world;
  std::string world_out;
  std::int64_t world_seed = -1;
  CLI::App* world_cmd = app.add_subcommand(
      "world", "Generate a world, check that its route is drivable, and draw its map");
  world_cmd->add_option("--scene", world.scene, "World name or world YAML file")->required();
  world_cmd->add_option("--seed", world_seed, "Seed overriding the description's")
      ->check(CLI::NonNegativeNumber);
  world_cmd->add_option("--out", world_out, "Output directory")->required();

  // sweep
  std::string sweep_file;
  std::string sweep_out;
  int sweep_jobs = 1;
  std::string sweep_shard = "0/1";
  bool sweep_merge = false;
  std::vector<std::string> sweep_repeats;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Run a scenario over grids of its fields, in parallel processes and shards");
  sweep_cmd->add_option("sweep", sweep_file, "Sweep YAML file")->required();
  sweep_cmd->add_option("--out", sweep_out, "Output directory")->required();
  sweep_cmd->add_option("--jobs", sweep_jobs, "Runs at a time, one process each")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sweep_cmd->add_option("--shard", sweep_shard, "Run only shard I of N (0-based: runs i % N == I)")
      ->capture_default_str();
  CLI::Option* repeat_option =
      sweep_cmd
          ->add_option("--repeat", sweep_repeats,
                       "Run only the runs of this repeat time, as the sweep writes it (repeatable; "
                       "sweeps with split_repeats)")
          ->allow_extra_args(false);
  sweep_cmd
      ->add_flag("--merge", sweep_merge,
                 "Only merge the finished runs into DIR/sweep.json (runs nothing)")
      ->excludes(repeat_option);
  CiReports sweep_reports;
  sweep_reports.AddOptions(sweep_cmd);

  // diff
  std::string diff_base;
  std::string diff_new;
  std::vector<std::string> diff_tolerances;
  CLI::App* diff_cmd = app.add_subcommand(
      "diff", "Compare run or sweep results with a baseline's; exit 3 on a regression");
  diff_cmd->add_option("base", diff_base, "Baseline output directory (run or sweep)")->required();
  diff_cmd->add_option("new", diff_new, "New output directory (run or sweep)")->required();
  diff_cmd
      ->add_option("--tolerance", diff_tolerances,
                   "METRIC=VALUE (absolute) or METRIC=VALUE% (relative to the baseline); "
                   "repeatable, overrides the scenario's expectations.regression")
      ->allow_extra_args(false);

  // report
  vtrb::scenarios::ReportRequest report;
  CLI::App* report_cmd = app.add_subcommand(
      "report", "Self-contained HTML report (and PNG plots) of a run, a sweep or a comparison");
  report_cmd->add_option("results", report.results, "Output directory of run, sweep or compare")
      ->required();
  report_cmd->add_option("--out", report.out_html, "HTML file (default RESULTS/report.html)");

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

  if (render_cmd->parsed()) {
    render.times = SplitCommas(times);
    render.out = out;
    render.lighting.headlights = vtrb::sim::ParseHeadlightMode(headlights, "--headlights");
    if (fog != "auto") render.lighting.fog_density_per_m = ParseFogDensity(fog);
    if (effects != "on" && effects != "off") {
      throw vtrb::InputError("--effects: '" + effects + "' is not on or off");
    }
    render.camera.effects = effects == "on";
    render.camera.renderer = vtrb::sim::ParseRendererKind(renderer, "--renderer");
    const auto result = vtrb::scenarios::RunRender(render);
    for (const auto& dir : result.image_dirs)
      std::cout << "wrote " << dir.string() << "/{left,right}.png\n";
    std::cout << "wrote " << result.contact_sheet.string() << "\n"
              << "at " << result.at_m << " m along the route\n"
              << "renderer: " << result.gl_renderer << ", " << result.mean_render_ms
              << " ms per stereo pair, effects " << result.mean_effects_ms << " ms\n";
  } else if (sun_cmd->parsed()) {
    vtrb::sim::LocalDateTime when{};
    try {
      when = vtrb::sim::ParseLocalDateTime(datetime);
      const vtrb::sim::SunPosition sun = vtrb::sim::ComputeSunPosition(where, when);
      std::cout << nlohmann::json{{"elevation_deg", sun.elevation_deg},
                                  {"azimuth_deg", sun.azimuth_deg}}
                       .dump()
                << "\n";
    } catch (const std::invalid_argument& e) {
      throw vtrb::InputError(e.what());
    }
  } else if (run_cmd->parsed()) {
    const vtrb::scenarios::Scenario scenario = vtrb::scenarios::LoadScenario(scenario_file);
    vtrb::scenarios::RunOptions options{.out = run_out, .oracle = oracle, .teach_dir = teach_dir};
    options.progress = MakeProgress();
    const auto summary = vtrb::scenarios::RunScenario(scenario, options);
    PrintSummary(summary);
    if (summary.at("teach").at("loaded").get<bool>()) {
      std::cout << "the teach was loaded from "
                << (teach_dir.empty() ? (std::filesystem::path(run_out) / "teach").string()
                                      : teach_dir)
                << "\n";
    }
    std::cout << "wrote " << (std::filesystem::path(run_out) / "summary.json").string() << "\n";
    const nlohmann::json expectations = summary.value("expectations", nlohmann::json());
    run_reports.Write({SuiteOf(scenario.name, summary.at("wall_s").get<double>(), expectations)},
                      {{scenario.name, summary}});
    if (!expectations.is_null() && !ReportChecks("", expectations)) return kExpectationFailed;
  } else if (diff_cmd->parsed()) {
    std::map<std::string, vtrb::scenarios::Tolerance> overrides;
    for (const std::string& text : diff_tolerances) {
      auto [metric, tolerance] = vtrb::scenarios::ParseTolerance(text);
      overrides.insert_or_assign(metric, tolerance);
    }
    const auto diff = vtrb::scenarios::DiffResults(diff_base, diff_new, overrides);
    std::cout << vtrb::scenarios::DiffTable(diff);
    if (diff.regressions > 0) return kExpectationFailed;
  } else if (compare_cmd->parsed()) {
    auto comparison = vtrb::scenarios::LoadComparison(compare_file);
    if (!compare_renderer.empty()) {
      comparison.renderer = vtrb::sim::ParseRendererKind(compare_renderer, "--renderer");
    }
    const auto result = vtrb::scenarios::RunComparison(comparison, compare_out, MakeProgress());
    std::cout << result.at("features").dump(1) << "\n"
              << "wrote " << (std::filesystem::path(compare_out) / "compare.json").string() << "\n";
  } else if (dataset_cmd->parsed()) {
    const auto dataset = vtrb::scenarios::LoadDataset(dataset_file);
    const auto result = vtrb::scenarios::GenerateDataset(dataset, dataset_out, MakeProgress());
    std::cout << nlohmann::json{{"frames", result.frames},
                                {"train_pairs", result.train_pairs},
                                {"validation_pairs", result.validation_pairs},
                                {"wall_s", result.wall_s},
                                {"mean_frame_ms", result.mean_frame_ms},
                                {"bytes", result.bytes}}
                     .dump()
              << "\n"
              << "wrote " << (std::filesystem::path(dataset_out) / "dataset.json").string() << "\n";
  } else if (export_cmd->parsed()) {
    vtrb::localization::ExportLearnedModel(export_model, export_out);
    std::cout << "wrote " << export_out << "\n";
  } else if (train_cmd->parsed()) {
    const auto config = vtrb::scenarios::LoadTrainConfig(train_file);
    std::filesystem::create_directories(train_out);
    vtrb::WriteFileAtomically(std::filesystem::path(train_out) / "train.yaml",
                              vtrb::scenarios::TrainConfigYaml(config));
    const auto result =
        vtrb::localization::learned::Train(config, train_data, train_out, MakeProgress());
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
  } else if (world_cmd->parsed()) {
    world.out = world_out;
    if (world_seed >= 0) world.seed = static_cast<std::uint64_t>(world_seed);
    std::cout << vtrb::scenarios::RunWorld(world).dump(2) << "\n";
  } else if (sweep_cmd->parsed()) {
    const vtrb::scenarios::Sweep sweep = vtrb::scenarios::LoadSweep(sweep_file);
    // Reports of the finished runs that `counts` takes (this shard's) and of the finished groups;
    // exit 3 when one of them failed an expectation.
    const auto report_sweep = [&](const std::function<bool(std::size_t)>& counts) {
      const nlohmann::json collected = vtrb::scenarios::CollectSweep(sweep, sweep_out);
      std::vector<vtrb::scenarios::JunitSuite> suites;
      std::vector<std::pair<std::string, nlohmann::json>> summaries;
      bool passed = true;
      for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
        const nlohmann::json& summary = collected.at("runs")[i].at("summary");
        if (summary.is_null() || !counts(i)) continue;
        const nlohmann::json expectations = summary.value("expectations", nlohmann::json());
        suites.push_back(
            SuiteOf(sweep.runs[i].id, summary.at("wall_s").get<double>(), expectations));
        summaries.emplace_back(sweep.runs[i].id, summary);
        if (!expectations.is_null())
          passed = ReportChecks(sweep.runs[i].id, expectations) && passed;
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
      sweep_reports.Write(suites, summaries, group_checks);
      return passed ? 0 : kExpectationFailed;
    };
    if (sweep_merge) {
      const nlohmann::json merged = vtrb::scenarios::MergeSweep(sweep, sweep_out);
      std::cout << "merged " << sweep.runs.size() - merged.at("missing").size() << " of "
                << sweep.runs.size() << " runs"
                << (merged.at("complete").get<bool>() ? "" : " (incomplete)") << "\nwrote "
                << (std::filesystem::path(sweep_out) / "sweep.json").string() << "\n";
      return report_sweep([](std::size_t) { return true; });
    }
    vtrb::scenarios::SweepOptions options{
        .out = sweep_out,
        .jobs = sweep_jobs,
        .shard = vtrb::scenarios::ParseShard(sweep_shard),
        .repeats = sweep_repeats,
        .executable = std::filesystem::read_symlink("/proc/self/exe"),
        .log = [](const std::string& line) { std::cerr << line << std::endl; }};
    const auto result = vtrb::scenarios::RunSweep(sweep, options);
    std::cout << "ran " << result.ran << ", skipped " << result.already_finished
              << " finished, failed " << result.failed.size() << " (this shard: " << result.in_shard
              << " of " << result.runs << " runs)\n";
    if (result.merged) {
      std::cout << "wrote " << (std::filesystem::path(sweep_out) / "sweep.json").string() << "\n";
    }
    const vtrb::scenarios::Shard shard = options.shard;
    const int outcome =
        report_sweep([&](std::size_t i) { return vtrb::scenarios::InShard(i, shard); });
    if (!result.failed.empty()) {
      std::cerr << "error: " << result.failed.size() << " runs failed, first "
                << result.failed.front() << " (see its log.txt)\n";
      return 1;
    }
    return outcome;
  } else if (report_cmd->parsed()) {
    const auto result = vtrb::scenarios::RunReport(report);
    for (const auto& png : result.figures) std::cout << "wrote " << png.string() << "\n";
    std::cout << "wrote " << result.html.string() << "\n";
  } else if (bench_cmd->parsed()) {
    std::tie(bench.width, bench.height) = ParseSize(size);
    bench.renderer = vtrb::sim::ParseRendererKind(bench_renderer, "--renderer");
    bench.work_dir =
        std::filesystem::temp_directory_path() / ("vtrbench_bench_" + std::to_string(::getpid()));
    const auto figures = vtrb::scenarios::RunBench(bench);
    std::filesystem::remove_all(bench.work_dir);
    std::cout << nlohmann::json(figures).dump() << "\n";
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
