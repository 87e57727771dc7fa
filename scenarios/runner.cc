#include "scenarios/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <utility>

#include "controller/local_path.h"
#include "controller/tracker_factory.h"
#include "localization/features/extractor_factory.h"
#include "localization/learned/learned_extractor.h"
#include "localization/map/pose_graph.h"
#include "localization/navigator/navigator.h"
#include "localization/stereo/stereo_features.h"
#include "localization/stereo/stereo_front_end.h"
#include "localization/stereo/stereo_matcher.h"
#include "localization/vo/visual_odometry.h"
#include "robot/gyro.h"
#include "robot/util/atomic_file.h"
#include "robot/util/fnv1a.h"
#include "robot/util/input_error.h"
#include "robot/wheel_odometry.h"
#include "scenarios/capture.h"
#include "scenarios/image_io.h"
#include "scenarios/pose_error.h"
#include "scenarios/render_job.h"
#include "scenarios/teach_driver.h"
#include "scenarios/teach_folder.h"
#include "scenarios/version.h"
#include "scenes/world.h"
#include "sim/scene_lighting.h"
#include "sim/stereo_camera.h"

namespace vtrb::scenarios {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// VO as configured by default, with the matcher of the scenario's VO features.
localization::VisualOdometry::Config VoConfig(const Scenario& scenario) {
  localization::VisualOdometry::Config config;
  config.matcher = localization::MatcherConfigFor(scenario.features);
  config.thinning_keyframe_m = scenario.vo_thinning_keyframe_m;
  config.odometry_scale = scenario.vo_wheel_scale;
  config.odometry_yaw = scenario.vo_gyro_yaw;
  if (scenario.vo_wheel_check) {
    config.odometry_check_m = 0.05;
    config.odometry_check_deg = 1.5;
  }
  return config;
}

/// Advances the world by `duration_ns`, adding each physics step's wheel speeds (and, with a
/// gyro, its yaw rate) to `odometry`, when the scenario has it.
void StepWithOdometry(sim::World& world, std::int64_t duration_ns,
                      std::optional<robot::WheelOdometry>& odometry,
                      std::optional<robot::Gyro>& gyro) {
  if (!odometry) {
    world.StepFor(duration_ns);
    return;
  }
  const double step_s = world.config().timestep_ns * 1e-9;
  world.StepFor(duration_ns, [&] {
    const std::optional<double> yaw_rate =
        gyro ? std::optional(gyro->Measure(world.VehicleTwist().angular_radps, step_s))
             : std::nullopt;
    odometry->Add(world.WheelSpeeds(), step_s, yaw_rate);
  });
}

/// The scenario's gyro for a drive (`drive`: 0 the teach, r + 1 repeat r), if it has one.
std::optional<robot::Gyro> GyroFor(const Scenario& scenario, std::uint64_t drive) {
  if (!scenario.gyro) return std::nullopt;
  // Its own stream, apart from the camera noise seeded by the same number.
  return robot::Gyro({.seed = (scenario.camera.noise_seed + drive) ^ 0x67797230ULL});
}

/// The scenario's wheel odometry for a drive, if it has one.
std::optional<robot::WheelOdometry> WheelOdometryFor(const Scenario& scenario,
                                                     const sim::World& world) {
  if (!scenario.wheel_odometry) return std::nullopt;
  return robot::WheelOdometry(world.config().grizzly);
}

/// The wheels' motion since the last frame for VO's predictions, when there is wheel odometry.
std::optional<Pose3> OdometryForVo(std::optional<robot::WheelOdometry>& odometry) {
  return odometry ? std::optional(odometry->TakeMotion()) : std::nullopt;
}

/// The stereo front end a scenario runs: VO's extractor at the extractors' default budget, and
/// localization's own when its kind or budget differ.
localization::StereoFrontEnd MakeFrontEnd(const robot::StereoRig& rig, const Scenario& scenario) {
  const auto extractor = [&](const std::string& kind, int max_features) {
    return localization::FeatureExtractorConfig{.kind = kind,
                                                .max_features = max_features,
                                                .model = scenario.model,
                                                .learned = scenario.learned};
  };
  const int vo_budget = localization::FeatureExtractorConfig{}.max_features;
  localization::StereoFrontEnd::Config config{
      .vo = extractor(scenario.features, vo_budget),
      .keypoints_with_depth = scenario.keypoints_with_depth};
  if (scenario.localization_features != scenario.features ||
      scenario.localization_max_features != vo_budget) {
    config.localization =
        extractor(scenario.localization_features, scenario.localization_max_features);
  }
  return localization::StereoFrontEnd(rig, config);
}

/// The camera (and control) period.
std::int64_t FrameNs(const Scenario& scenario) {
  return static_cast<std::int64_t>(std::llround(1e9 / scenario.camera_rate_hz));
}

/// One TUM trajectory line: t x y z qx qy qz qw.
std::string TumLine(double t_s, const Pose3& T) {
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream line;
  line.precision(9);
  line << t_s << " " << T.translation().x() << " " << T.translation().y() << " "
       << T.translation().z() << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w()
       << "\n";
  return line.str();
}

nlohmann::json Quartiles(std::vector<int> values) {
  if (values.empty()) return {{"min", 0}, {"q1", 0}, {"median", 0}, {"q3", 0}, {"max", 0}};
  std::sort(values.begin(), values.end());
  auto at = [&](double q) {
    const double pos = q * (values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - lo) * (values[hi] - values[lo]);
  };
  return {{"min", values.front()},
          {"q1", at(0.25)},
          {"median", at(0.5)},
          {"q3", at(0.75)},
          {"max", values.back()}};
}

/// Teaches the route: the scripted driver follows it on ground truth while VO makes keyframes,
/// which become the map's teach run; the ground-truth trajectory is the taught path for the
/// metrics. `progress` gets the fraction of the route driven.
Taught Teach(const Scenario& scenario, const scenes::Route& route, sim::World& world,
             sim::StereoCamera& camera, const sim::SceneLighting& scene_lighting,
             localization::StereoFrontEnd& front_end, const std::function<void(double)>& progress) {
  const auto frame_ns = FrameNs(scenario);
  const double dt_s = frame_ns * 1e-9;
  const Eigen::Vector2d start = route.PointAt(0.0);
  world.PlaceVehicle(start.x(), start.y(), route.HeadingAt(0.0));
  TeachDriver driver(route, {.speed_mps = scenario.teach_speed_mps, .seed = scenario.seeds.teach});
  localization::VisualOdometry teach_vo(VoConfig(scenario));
  std::optional<robot::WheelOdometry> teach_odometry = WheelOdometryFor(scenario, world);
  std::optional<robot::Gyro> teach_gyro = GyroFor(scenario, 0);
  Taught taught;
  const sim::LocalDateTime teach_start = sim::ParseLocalDateTime(scenario.teach_datetime);
  camera.Restart(scenario.camera.noise_seed);
  const double teach_limit_s = 3.0 * route.Length() / scenario.teach_speed_mps + 30.0;
  while (!driver.finished() && world.t_ns() * 1e-9 < teach_limit_s) {
    const Pose3 T_world_vehicle = world.T_world_vehicle();
    const robot::StereoFrame frame =
        Capture(world, camera, scene_lighting, teach_start, world.t_ns());
    localization::VoUpdate vo =
        teach_vo.Track(world.t_ns(), front_end.Process(frame), OdometryForVo(teach_odometry));
    if (vo.keyframe) {
      if (taught.keyframes == 0) taught.T_world_map = T_world_vehicle;
      taught.T_world_vertex.push_back(T_world_vehicle);
      // The map holds the localization features (the VO features when of the same type).
      taught.map.AddKeyframe(localization::PoseGraph::kTeachRun, vo.keyframe->t_ns,
                             front_end.ForLocalization(frame, std::move(vo.keyframe->features)),
                             vo.keyframe->T_previous_keyframe);
      ++taught.keyframes;
    }
    if (taught.path_gt.empty() ||
        (T_world_vehicle.translation().head<2>() - taught.path_gt.back()).norm() > 0.05) {
      taught.path_gt.push_back(T_world_vehicle.translation().head<2>());
    }
    world.SetTwist(driver.Update(T_world_vehicle, dt_s));
    StepWithOdometry(world, frame_ns, teach_odometry, teach_gyro);
    progress(driver.progress_m() / route.Length());
  }
  if (!driver.finished() || taught.keyframes < 2) {
    throw std::runtime_error("teach did not reach the route's end");
  }
  for (std::size_t i = 1; i < taught.path_gt.size(); ++i) {
    taught.distance_m += (taught.path_gt[i] - taught.path_gt[i - 1]).norm();
  }
  return taught;
}

/// Window of the taught map's drift in summaries: about the travel of a repeat on VO through a
/// stretch where localization fails.
constexpr double kMapDriftWindowM = 10.0;

/// A map drift for summary.json; null when the taught path is shorter than a window.
nlohmann::json MapDriftJson(const MapDrift& drift) {
  if (drift.windows == 0) return nullptr;
  return {{"window_m", drift.window_m},
          {"max_percent", drift.max_percent},
          {"max_m", drift.max_m},
          {"at_m", drift.at_m},
          {"median_percent", drift.median_percent}};
}

/// The run's map file: a hard link to the teach folder's map when there is one (a whole-loop map
/// of learned features is about 0.9 GB), else written.
void WriteRunMap(const localization::PoseGraph& map, const std::filesystem::path& teach_dir,
                 const std::filesystem::path& file) {
  if (!teach_dir.empty()) {
    std::error_code error;
    std::filesystem::remove(file, error);
    std::filesystem::create_hard_link(teach_dir / "map.vtrbmap", file, error);
    if (!error) return;  // else (another file system) a copy
  }
  localization::SavePoseGraph(map, file);
}

/// The repeats of DIR/summary.json.partial when an earlier run of this very scenario (the same
/// effective scenario.yaml and oracle mode) left it there, killed after finishing them; an empty
/// array otherwise.
nlohmann::json FinishedRepeats(const Scenario& scenario, const RunOptions& options) {
  const std::filesystem::path partial = options.out / "summary.json.partial";
  const std::filesystem::path written = options.out / "scenario.yaml";
  std::error_code error;
  if (!std::filesystem::exists(partial, error) || !std::filesystem::exists(written, error) ||
      ReadFileBytes(written) != ScenarioYaml(scenario)) {
    return nlohmann::json::array();
  }
  const nlohmann::json summary = nlohmann::json::parse(ReadFileBytes(partial), nullptr, false);
  if (summary.is_discarded() || !summary.is_object() ||
      summary.value("oracle", !options.oracle) != options.oracle || !summary.contains("repeats") ||
      !summary.at("repeats").is_array() || summary.at("repeats").size() > scenario.repeats.size()) {
    return nlohmann::json::array();
  }
  // They must be this scenario's first repeats, in order.
  const nlohmann::json& repeats = summary.at("repeats");
  for (std::size_t r = 0; r < repeats.size(); ++r) {
    if (!repeats[r].is_object() || repeats[r].value("label", "") != scenario.repeats[r].label) {
      return nlohmann::json::array();
    }
  }
  return repeats;
}

/// A run's teach folder: the shared one given, or the run's own (DIR/teach), from which a rerun
/// after a kill loads the teach instead of driving it again. It is locked until the teach is
/// loaded from it, or taught and saved into it, so that runs sharing it teach once.
class TeachFolder {
 public:
  using Report = std::function<void(double, const std::string&)>;

  /// Loads the teach saved there, or takes the folder's lock (reporting while it waits) and loads
  /// what another run taught meanwhile. A teach that failed there fails the same way again: the
  /// runs sharing it stop here.
  TeachFolder(const Scenario& scenario, const RunOptions& options, const Report& report)
      : shared_(!options.teach_dir.empty()),
        dir_(shared_ ? options.teach_dir : options.out / "teach"),
        settings_(TeachSettingsYaml(scenario)) {
    loaded_ = Load();
    if (loaded_) return;
    lock_.emplace(dir_, [&] { report(0.0, "waiting for the teach"); });
    loaded_ = Load();  // taught while this waited
    if (loaded_) {
      lock_.reset();
    } else if (shared_) {
      ThrowIfTeachFailed(dir_, settings_);
    }
  }

  bool loaded() const { return loaded_.has_value(); }
  const std::filesystem::path& dir() const { return dir_; }

  /// The loaded teach, else the one `drive` teaches, saved into the folder; then unlocks. A
  /// failure of `drive` is recorded in a shared folder for the runs that wait for it.
  Taught Take(const std::function<Taught()>& drive) {
    if (loaded_) return std::move(*loaded_);
    Taught taught = [&] {
      try {
        return drive();
      } catch (const std::exception& e) {
        if (lock_ && shared_) RecordFailedTeach(dir_, settings_, e.what());
        throw;
      }
    }();
    if (lock_) SaveTaught(taught, settings_, dir_);
    lock_.reset();
    return taught;
  }

 private:
  /// A saved teach never changes (teach.json is written last, atomically), so it loads unlocked.
  /// The run's own folder holding another scenario's teach is emptied: it is only a cache.
  std::optional<Taught> Load() {
    try {
      return LoadTaught(settings_, dir_);
    } catch (const InputError&) {
      if (shared_) throw;
      std::filesystem::remove_all(dir_);
      return std::nullopt;
    }
  }

  bool shared_;
  std::filesystem::path dir_;
  std::string settings_;
  std::optional<Taught> loaded_;
  std::optional<TeachLock> lock_;
};

/// A repeat's record: its tables, written while it runs (FILE.partial grows frame by frame, so a
/// reader can follow the repeat and a crash keeps what it reached; it becomes FILE at the
/// repeat's end), and the ground-truth metrics of its summary.json row.
class RepeatRecord {
 public:
  RepeatRecord(const std::filesystem::path& dir, const Eigen::Vector2d& start)
      : frames_(dir / "frames.csv"),
        localizations_(dir / "localizations.csv"),
        tum_estimated_(dir / "trajectory_estimated.tum"),
        tum_true_(dir / "trajectory_true.tum"),
        previous_(start) {
    frames_ << "t_s,distance_along_m,lateral_estimated_m,lateral_true_m,localized,vo_inliers,"
               "localization_inliers,linear_mps,angular_radps\n";
    // One row per localization attempt: what it gave and what the prior was, against the truth.
    localizations_ << "t_s,vertex,inliers,success,taken,refused,error_m,error_deg,prior_error_m,"
                      "prior_error_deg,guided,retry,reacquired\n";
  }

  /// A localization attempt. Its errors are relative to the vertex it localized against, as the
  /// localizer sees it: the taught map's own VO drift is not the localization's.
  void Localization(double t_s, const localization::NavigatorUpdate& nav, const Taught& taught,
                    const Pose3& T_world_true) {
    const localization::LocalizationResult& result = *nav.localization;
    inliers_.push_back(result.inliers);
    const Pose3 T_vertex_true =
        taught.T_world_vertex.at(result.vertex.index).inverse() * T_world_true;
    const PlanarError prior = PlanarErrorOf(T_vertex_true, nav.T_vertex_prior);
    const bool taken = result.success && !nav.refused;
    localizations_ << t_s << "," << result.vertex.index << "," << result.inliers << ","
                   << (result.success ? 1 : 0) << "," << (taken ? 1 : 0) << ","
                   << (nav.refused ? 1 : 0) << ",";
    if (result.success) {
      const PlanarError error = PlanarErrorOf(T_vertex_true, result.T_vertex_live);
      localizations_ << error.m << "," << error.deg;
      if (IsWrongPose(error)) {
        ++wrong_localizations_;
        if (taken) ++wrong_localizations_taken_;
      }
    } else {
      localizations_ << ",";  // a failed attempt gives no pose
    }
    localizations_ << "," << prior.m << "," << prior.deg << "," << (nav.guided ? 1 : 0) << ","
                   << (nav.retry ? 1 : 0) << "," << (nav.reacquired ? 1 : 0) << "\n";
  }

  /// A frame: the vehicle at T_world_true, the navigator's state, VO's inliers and the command.
  /// Returns the lateral error to the ground-truth taught path `taught_gt`.
  double Frame(double t_s, const Pose3& T_world_true, const localization::NavigatorUpdate& nav,
               int vo_inliers, const robot::TwistCommand& twist, const Taught& taught) {
    const Eigen::Vector2d position = T_world_true.translation().head<2>();
    const double error = scenes::DistanceToPolyline(taught.path_gt, position);
    sum_sq_ += error * error;
    max_error_ = std::max(max_error_, error);
    ++samples_;
    // Distance driven while not localized (on VO), measured on ground truth.
    distance_ += (position - previous_).norm();
    if (!nav.state.localized) vo_distance_failed_ += (position - previous_).norm();
    previous_ = position;
    frames_ << t_s << "," << nav.state.distance_along_m << "," << nav.state.lateral_error_m << ","
            << error << "," << (nav.state.localized ? 1 : 0) << "," << vo_inliers << ","
            << (nav.localization ? nav.localization->inliers : -1) << "," << twist.linear_mps << ","
            << twist.angular_radps << "\n";
    tum_estimated_ << TumLine(t_s, taught.T_world_map * nav.state.T_map_vehicle);
    tum_true_ << TumLine(t_s, T_world_true);
    for (StreamedFile* file : {&frames_, &localizations_, &tum_estimated_, &tum_true_}) {
      file->Flush();
    }
    return error;
  }

  /// Renames the tables into place.
  void Commit() {
    for (StreamedFile* file : {&frames_, &localizations_, &tum_estimated_, &tum_true_}) {
      file->Commit();
    }
  }

  /// The metrics of summary.json's row, with the navigator's counts.
  nlohmann::json MetricsJson(const localization::PathState& state) const {
    return {{"distance_m", distance_},
            {"rmse_m", std::sqrt(sum_sq_ / std::max(samples_, 1))},
            {"max_error_m", max_error_},
            {"localization_attempts", state.attempts},
            {"localization_failures", state.failures},
            {"localization_refused", state.refused},
            {"localization_guided_retries", state.guided_retries},
            {"localization_guided_retries_taken", state.guided_retries_taken},
            {"wrong_localizations", wrong_localizations_},
            {"wrong_localizations_taken", wrong_localizations_taken_},
            {"vo_distance_during_failures_m", vo_distance_failed_},
            {"inliers", Quartiles(inliers_)}};
  }

 private:
  StreamedFile frames_;
  StreamedFile localizations_;
  StreamedFile tum_estimated_;
  StreamedFile tum_true_;
  std::vector<int> inliers_;
  int wrong_localizations_ = 0;        ///< successes with a wrong pose (IsWrongPose)
  int wrong_localizations_taken_ = 0;  ///< and of them taken
  double sum_sq_ = 0.0;
  double max_error_ = 0.0;
  int samples_ = 0;
  double distance_ = 0.0;
  double vo_distance_failed_ = 0.0;
  Eigen::Vector2d previous_;
};

/// What the repeats of a run share: the scenario's simulator, camera and front end, and what the
/// teach left.
struct RepeatContext {
  const Scenario& scenario;
  const RunOptions& options;
  const scenes::Route& route;
  sim::World& world;
  sim::StereoCamera& camera;
  const sim::SceneLighting& scene_lighting;
  localization::StereoFrontEnd& front_end;
  const Taught& taught;
  const controller::TaughtPath& taught_path;
};

/// The stack a repeat drives with: VO (with the wheels and gyro when the scenario has them), the
/// navigator on the taught map, the local path and the tracker.
struct RepeatStack {
  localization::VisualOdometry vo;
  std::optional<robot::WheelOdometry> odometry;
  std::optional<robot::Gyro> gyro;
  localization::Navigator navigator;
  controller::LocalPathBuilder local_path;
  std::unique_ptr<controller::PathTracker> tracker;
};

/// The navigator of a repeat: the localizer of the scenario's settings for the localization
/// features, and the scenario's prior check.
localization::Navigator::Config NavigatorConfig(const Scenario& scenario) {
  localization::Navigator::Config config;
  config.localizer =
      localization::LocalizerConfigFor(scenario.localizer, scenario.localization_features);
  config.prior_check = scenario.prior_check;
  return config;
}

/// A repeat's summary.json row: how it ended, and the record's metrics.
nlohmann::json RepeatRow(const Scenario& scenario, const RepeatSpec& spec, bool completed,
                         bool left_corridor, bool stalled, double end_error_m,
                         const RepeatRecord& record, const localization::PathState& state) {
  // The end reached on the ground, not only by the estimate: a repeat that drove on drifting VO
  // can finish by the estimate short of the taught path's end.
  const bool reached_end = completed && end_error_m <= scenario.corridor_m;
  nlohmann::json row = {
      {"label", spec.label},
      {"datetime", spec.datetime.substr(0, 10) + "T" + spec.datetime.substr(11, 5)},
      {"features", scenario.localization_features},
      {"vo_features", scenario.features},
      {"completed", completed},
      {"autonomous", reached_end && !left_corridor && !stalled},
      {"reached_end", reached_end},
      {"end_error_m", end_error_m},
      {"left_corridor", left_corridor},
      {"stalled", stalled}};
  row.update(record.MetricsJson(state));
  return row;
}

/// Repeat `r` of the scenario, from the route's start offset sideways by `offset_draw` (in
/// [-1, 1]) times the scenario's largest offset: the lock-step loop of render, perceive,
/// navigate, control and simulate until the end, the corridor's edge, a stall or the time limit.
/// Writes the repeat's folder; returns its summary.json row. `progress` gets the share of the
/// taught path driven.
nlohmann::json RunRepeat(const RepeatContext& c, std::size_t r, double offset_draw,
                         const std::function<void(double)>& progress) {
  const Scenario& scenario = c.scenario;
  sim::World& world = c.world;
  const RepeatSpec& spec = scenario.repeats[r];
  const auto repeat_wall = Clock::now();
  const std::filesystem::path dir = c.options.out / ("repeat_" + std::to_string(r));
  std::filesystem::create_directories(dir);
  const sim::LocalDateTime repeat_start = sim::ParseLocalDateTime(spec.datetime);
  c.camera.Restart(scenario.camera.noise_seed + r + 1);
  const auto frame_ns = FrameNs(scenario);
  const double dt_s = frame_ns * 1e-9;

  // Start at the route's start, offset sideways by a seeded amount.
  const double offset = scenario.start_offset_m * offset_draw;
  const double heading = c.route.HeadingAt(0.0);
  const Eigen::Vector2d p0 =
      c.route.PointAt(0.0) + offset * Eigen::Vector2d(-std::sin(heading), std::cos(heading));
  world.PlaceVehicle(p0.x(), p0.y(), heading);
  RepeatStack stack{
      .vo = localization::VisualOdometry(VoConfig(scenario)),
      .odometry = WheelOdometryFor(scenario, world),
      .gyro = GyroFor(scenario, r + 1),
      .navigator = localization::Navigator(c.taught.map, world.rig(), NavigatorConfig(scenario)),
      .local_path = controller::LocalPathBuilder(c.taught_path, {}),
      .tracker = controller::MakeTracker(scenario.controller)};
  stack.navigator.Start(Pose3::Identity());

  RepeatRecord record(dir, world.T_world_vehicle().translation().head<2>());
  bool left_corridor = false;
  bool completed = false;
  bool stalled = false;
  double still_s = 0.0;
  int saved_images = 0;
  const double limit_s = 3.0 * c.route.Length() / scenario.teach_speed_mps + 60.0;
  while (world.t_ns() * 1e-9 < limit_s) {
    // Perceive and navigate.
    const double t_s = world.t_ns() * 1e-9;
    const Pose3 T_world_true = world.T_world_vehicle();
    const robot::StereoFrame frame =
        Capture(world, c.camera, c.scene_lighting, repeat_start, world.t_ns());
    localization::VoUpdate update =
        stack.vo.Track(world.t_ns(), c.front_end.Process(frame), OdometryForVo(stack.odometry));
    if (update.keyframe) {
      update.keyframe->features =
          c.front_end.ForLocalization(frame, std::move(update.keyframe->features));
    }
    const localization::NavigatorUpdate nav = stack.navigator.Update(update);
    if (nav.localization) record.Localization(t_s, nav, c.taught, T_world_true);

    // Control on the estimate (or on ground truth in oracle mode).
    const controller::LocalPath path =
        stack.local_path.Build(c.options.oracle ? T_world_true : nav.state.T_map_vehicle);
    const robot::TwistCommand twist = stack.tracker->Update(path);
    const double error = record.Frame(t_s, T_world_true, nav, update.inliers, twist, c.taught);
    const double along = stack.local_path.progress_m() / c.taught_path.length_m();
    if (scenario.images_per_repeat > 0 &&
        along >= double(saved_images) / scenario.images_per_repeat) {
      WritePng(dir / ("left_" + std::to_string(saved_images) + ".png"), frame.left);
      ++saved_images;
    }
    if (error > scenario.corridor_m) {
      left_corridor = true;
      break;
    }

    // Done at the end; stalled if standing still for 10 s before it.
    if (path.distance_to_end_m < 0.3 && twist.linear_mps == 0.0) {
      completed = true;
      break;
    }
    still_s = std::abs(twist.linear_mps) < 0.02 ? still_s + dt_s : 0.0;
    if (still_s > 10.0) {
      stalled = true;
      break;
    }
    world.SetTwist(twist);
    StepWithOdometry(world, frame_ns, stack.odometry, stack.gyro);
    progress(along);
  }

  record.Commit();
  const double end_error_m =
      (world.T_world_vehicle().translation().head<2>() - c.taught.path_gt.back()).norm();
  nlohmann::json row = RepeatRow(scenario, spec, completed, left_corridor, stalled, end_error_m,
                                 record, stack.navigator.state());
  row["sim_s"] = world.t_ns() * 1e-9;
  row["wall_s"] = SecondsSince(repeat_wall);
  return row;
}

/// Writes the run's copies of what the teach left: the map (map.vtrbmap) and the ground-truth
/// taught path for maps in reports (teach_path.csv: world x, y every 5 cm).
void WriteTeachOutputs(const Taught& taught, const std::filesystem::path& teach_dir,
                       const std::filesystem::path& out) {
  WriteRunMap(taught.map, teach_dir, out / "map.vtrbmap");
  std::ostringstream teach_path;
  teach_path << "x_m,y_m\n";
  for (const Eigen::Vector2d& p : taught.path_gt) teach_path << p.x() << "," << p.y() << "\n";
  WriteFileAtomically(out / "teach_path.csv", teach_path.str());
}

/// The taught path the controller follows: the map's (estimated, map frame), or in oracle mode,
/// where the controller gets ground truth, the ground-truth teach path in the world frame (the
/// map's path carries the teach run's VO drift).
controller::TaughtPath TaughtPathFor(const Taught& taught, bool oracle) {
  if (oracle) return controller::TaughtPath(taught.path_gt, {});
  std::vector<Eigen::Vector2d> taught_map;
  for (const Pose3& T : taught.map.RunPoses(localization::PoseGraph::kTeachRun)) {
    const Eigen::Vector2d p = T.translation().head<2>();
    if (taught_map.empty() || (p - taught_map.back()).norm() > 1e-3) taught_map.push_back(p);
  }
  return controller::TaughtPath(taught_map, {});
}

/// Readies DIR for a run: creates it, drops an earlier run's partial summary unless its repeats
/// are kept (it is rewritten after the next repeat), and removes the temporaries of writers
/// killed before their rename.
void PrepareOutput(const std::filesystem::path& out, bool keeps_repeats) {
  std::filesystem::create_directories(out);
  if (!keeps_repeats) std::filesystem::remove(out / "summary.json.partial");
  RemoveStrayTemporaries(out);
}

/// The summary's teach block.
nlohmann::json TeachJson(const Scenario& scenario, const Taught& taught, bool loaded,
                         const MapDrift& map_drift) {
  return {{"datetime",
           scenario.teach_datetime.substr(0, 10) + "T" + scenario.teach_datetime.substr(11, 5)},
          {"distance_m", taught.distance_m},
          {"keyframes", taught.keyframes},
          {"loaded", loaded},
          {"map_drift", MapDriftJson(map_drift)}};
}

/// Runs the scenario's repeats after those already in `repeats` (kept from an earlier run),
/// appending each one's row and calling `after_each` then. Each repeat's start offset is drawn in
/// turn from the repeat seed, also for the repeats kept from before.
void RunRepeats(const RepeatContext& c, nlohmann::json& repeats,
                const std::function<void(double, const std::string&)>& report,
                const std::function<void()>& after_each) {
  const Scenario& scenario = c.scenario;
  const double total_work = 1.0 + scenario.repeats.size();
  std::mt19937_64 offsets(scenario.seeds.repeats);
  if (!repeats.empty()) {
    report(1.0 / total_work, "kept " + std::to_string(repeats.size()) + " finished repeats");
  }
  for (std::size_t r = 0; r < scenario.repeats.size(); ++r) {
    const double offset_draw = 2.0 * static_cast<double>(offsets() >> 11) * 0x1.0p-53 - 1.0;
    if (r < repeats.size()) continue;
    repeats.push_back(RunRepeat(c, r, offset_draw, [&](double along) {
      report((1.0 + r + along) / total_work, "repeat " + scenario.repeats[r].label);
    }));
    after_each();
  }
}

}  // namespace

std::string TeachSettingsYaml(const Scenario& scenario) {
  // The fields only repeats read, at their defaults; everything else can change the teach.
  Scenario teach = scenario;
  const Scenario defaults;
  teach.name = "teach";
  teach.repeats.clear();
  teach.localizer = defaults.localizer;
  teach.controller = defaults.controller;
  teach.corridor_m = defaults.corridor_m;
  teach.start_offset_m = defaults.start_offset_m;
  teach.seeds.repeats = defaults.seeds.repeats;
  teach.images_per_repeat = defaults.images_per_repeat;
  teach.expectations = defaults.expectations;
  teach.prior_check = defaults.prior_check;
  std::string yaml = ScenarioYaml(teach);
  // The contents of the world file and of a learned model, not only their names.
  yaml += "# world file:\n" + ReadFileBytes(scenes::ResolveWorldFile(scenario.world));
  const auto uses = [&](const char* kind) {
    return scenario.features == kind || scenario.localization_features == kind;
  };
  if (uses("learned") || uses("torchscript")) {
    const std::filesystem::path model = scenario.model.empty()
                                            ? localization::DefaultLearnedModel()
                                            : std::filesystem::path(scenario.model);
    char hash[32];
    std::snprintf(hash, sizeof(hash), "%016llx",
                  static_cast<unsigned long long>(Fnv1a64(ReadFileBytes(model))));
    yaml += "\n# learned model FNV-1a 64: " + std::string(hash) + "\n";
    // Teaches made before the extractor took the paper's sampling and normalisation hold other
    // descriptors: their keys differ by this line.
    yaml += "# learned post-processing: the reference's\n";
  }
  return yaml;
}

nlohmann::json RunScenario(const Scenario& scenario, const RunOptions& options) {
  const auto wall_start = Clock::now();
  auto report = [&](double fraction, const std::string& status) {
    if (options.progress) options.progress(fraction, status);
  };
  TeachFolder teach_folder(scenario, options, report);
  // The repeats an earlier run of the same scenario into DIR finished before it was killed.
  nlohmann::json repeats = FinishedRepeats(scenario, options);
  PrepareOutput(options.out, !repeats.empty());

  // The world, the part of its route to teach, the simulator, the renderer and the front end.
  const scenes::GeneratedWorld generated =
      LoadAndGenerateWorld(scenario.world, options.out / "world");
  const scenes::Route route = RoutePart(generated.route, scenario.route);
  sim::World world(generated, {});
  sim::StereoCamera camera(
      world, {.renderer = scenario.camera.renderer, .effects = scenario.camera.effects});
  localization::StereoFrontEnd front_end = MakeFrontEnd(world.rig(), scenario);
  WriteFileAtomically(options.out / "scenario.yaml", ScenarioYaml(scenario));
  const double total_work = 1.0 + scenario.repeats.size();

  // The teach: loaded from the teach folder when it holds this teach, otherwise driven (and saved
  // there).
  const bool teach_loaded = teach_folder.loaded();
  report(0.0, teach_loaded ? "teach loaded" : "teach");
  const sim::SceneLighting scene_lighting = MakeSceneLighting(
      scenario.place, scenario.lighting.headlights, scenario.lighting.fog_density_per_m);
  const Taught taught = teach_folder.Take([&] {
    return Teach(scenario, route, world, camera, scene_lighting, front_end,
                 [&](double fraction) { report(fraction / total_work, "teach"); });
  });
  const MapDrift map_drift = MapDriftOf(taught.map.RunPoses(localization::PoseGraph::kTeachRun),
                                        taught.T_world_vertex, kMapDriftWindowM);
  WriteTeachOutputs(taught, teach_folder.dir(), options.out);
  const controller::TaughtPath taught_path = TaughtPathFor(taught, options.oracle);

  // The summary: rewritten as summary.json.partial after each repeat (a run of many repeats that
  // crashes keeps the rows of those it finished, and a rerun goes on from there), summary.json
  // once all are done.
  const auto summary_of = [&] {
    return nlohmann::json{{"format_version", kSummaryFormatVersion},
                          {"vtrbench_version", kVtrbenchVersion},
                          {"scenario", scenario.name},
                          {"scene", generated.name},
                          {"oracle", options.oracle},
                          {"teach", TeachJson(scenario, taught, teach_loaded, map_drift)},
                          {"repeats", repeats},
                          {"wall_s", SecondsSince(wall_start)}};
  };
  const std::filesystem::path partial_summary = options.out / "summary.json.partial";

  // The repeats.
  const RepeatContext context{.scenario = scenario,
                              .options = options,
                              .route = route,
                              .world = world,
                              .camera = camera,
                              .scene_lighting = scene_lighting,
                              .front_end = front_end,
                              .taught = taught,
                              .taught_path = taught_path};
  RunRepeats(context, repeats, report,
             [&] { WriteFileAtomically(partial_summary, summary_of().dump(2) + "\n"); });

  nlohmann::json summary = summary_of();
  if (!scenario.expectations.empty()) {
    summary["expectations"] = ChecksJson(CheckExpectations(scenario.expectations, repeats));
  }
  WriteFileAtomically(options.out / "summary.json", summary.dump(2) + "\n");
  std::filesystem::remove(partial_summary);
  report(1.0, "done");
  return summary;
}

}  // namespace vtrb::scenarios
