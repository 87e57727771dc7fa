#include "scenarios/bench.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <optional>
#include <vector>

#include "controller/local_path.h"
#include "controller/tracker_factory.h"
#include "localization/features/extractor_factory.h"
#include "localization/matching/descriptor_matcher.h"
#include "localization/pose/point_alignment.h"
#include "localization/stereo/stereo_features.h"
#include "localization/stereo/stereo_front_end.h"
#include "localization/vo/visual_odometry.h"
#include "robot/util/input_error.h"
#include "robot/util/statistics.h"
#include "scenarios/render_job.h"
#include "scenarios/scenario.h"
#include "sim/scene_lighting.h"
#include "sim/stereo_camera.h"

namespace vtrb::scenarios {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Throws vtrb::InputError naming the option of a request that cannot run.
void CheckRequest(const BenchRequest& request) {
  if (!localization::IsFeatureKind(request.features)) {
    throw InputError("--features: must be " + std::string(localization::kFeatureKinds) + ", not '" +
                     request.features + "'");
  }
  if (request.frames < 3) throw InputError("bench: frames must be >= 3");
  if (!request.model.empty() && request.features != "learned" &&
      request.features != "torchscript") {
    throw InputError("--model: only with --features learned or torchscript");
  }
  if (!localization::IsFeatureBudget(request.max_features)) {
    throw InputError("--max-features: must be 1 to 10000, not " +
                     std::to_string(request.max_features));
  }
}

/// The front end as a scenario with these features and its other settings at their defaults
/// runs it.
localization::StereoFrontEnd::Config FrontEndConfig(const BenchRequest& request) {
  const Scenario defaults;
  return {.vo = {.kind = request.features,
                 .max_features = request.max_features,
                 .model = request.model,
                 .learned = {.input_divisor = request.learned.input_divisor,
                             .keypoint_window = request.learned.keypoint_window,
                             .white_balance = defaults.learned.white_balance}},
          .keypoints_with_depth = defaults.keypoints_with_depth};
}

/// Milliseconds of each stage, one value a frame.
struct StageTimes {
  std::vector<double> render, physics, effects, stereo, extract, match, ransac, control;
};

/// Matching of a frame against the previous one, then RANSAC on the matched landmarks, with VO's
/// settings.
class FrameToFrame {
 public:
  void Time(const localization::StereoFeatures& live, const localization::StereoFeatures& previous,
            StageTimes& times) const {
    auto start = std::chrono::steady_clock::now();
    const localization::Matches matches = matcher_.Match(live.features, previous.features);
    times.match.push_back(MillisecondsSince(start));
    std::vector<Eigen::Vector3d> source;
    std::vector<Eigen::Vector3d> target;
    std::vector<double> weights;
    for (const localization::Match& match : matches) {
      source.push_back(live.landmarks_vehicle[match.query]);
      target.push_back(previous.landmarks_vehicle[match.train]);
      weights.push_back(localization::RangeWeight(source.back(), target.back()));
    }
    start = std::chrono::steady_clock::now();
    ransac_.Estimate(source, target, weights);
    times.ransac.push_back(MillisecondsSince(start));
  }

 private:
  localization::VisualOdometry::Config vo_;
  localization::DescriptorMatcher matcher_{vo_.matcher};
  localization::RansacPoseEstimator ransac_{vo_.ransac};
};

}  // namespace

std::map<std::string, double> RunBench(const BenchRequest& request) {
  CheckRequest(request);
  // An unknown or unbuilt feature kind throws here, before the world is made.
  const localization::StereoFrontEnd::Config front_end_config = FrontEndConfig(request);

  // A world with the camera at the requested size (focal length scaled with the width).
  sim::World::Config config;
  config.rig.width = request.width;
  config.rig.height = request.height;
  config.rig.focal_px *= request.width / 512.0;
  localization::StereoFrontEnd front_end(robot::StereoRig(config.rig), front_end_config);
  const scenes::GeneratedWorld generated = LoadAndGenerateWorld(request.scene, request.work_dir);
  sim::World world(generated, config);
  world.PlaceOnRoute(0.0);
  const sim::SceneLighting scene_lighting({});
  const sim::LocalDateTime noon_start = sim::ParseLocalDateTime("2021-08-03 12:00");
  sim::StereoCamera camera(world, {.renderer = request.renderer});
  // The controller on the world's route (world frame), as the runner drives it at 10 Hz.
  const controller::TaughtPath path(generated.route.points(), {});
  controller::LocalPathBuilder local_path(path, {});
  const std::unique_ptr<controller::PathTracker> tracker = controller::MakeTracker({});

  // Drive along the route, rendering at 10 Hz; time the physics, the render, the camera stage
  // (the lighting update for the frame's time, the sun's place and occlusion, then the camera),
  // the front end (stereo, features), frame-to-frame matching and RANSAC, and the tracker
  // separately.
  StageTimes times;
  const FrameToFrame frame_to_frame;
  world.SetTwist({.linear_mps = 0.8, .angular_radps = 0.0});
  camera.Capture(world, scene_lighting.At(noon_start));  // warm-up: first use compiles shaders
  std::optional<localization::StereoFeatures> previous;
  for (int i = 0; i < request.frames; ++i) {
    auto start = std::chrono::steady_clock::now();
    world.StepFor(100'000'000);
    times.physics.push_back(MillisecondsSince(start));

    start = std::chrono::steady_clock::now();
    const sim::Lighting lighting = scene_lighting.At(noon_start, world.t_ns());
    const double lighting_ms = MillisecondsSince(start);
    const robot::StereoFrame frame = camera.Capture(world, lighting);
    times.render.push_back(camera.last_timing().render_ms);
    times.effects.push_back(lighting_ms + camera.last_timing().camera_ms);

    // Stereo disparity, then features of the left image lifted to 3D, as the closed loop does.
    localization::StereoFeatures live = front_end.Process(frame);
    times.stereo.push_back(front_end.last_timing().stereo_ms);
    times.extract.push_back(front_end.last_timing().extract_ms);
    if (previous) frame_to_frame.Time(live, *previous, times);
    previous = std::move(live);

    start = std::chrono::steady_clock::now();
    tracker->Update(local_path.Build(world.T_world_vehicle()));
    times.control.push_back(MillisecondsSince(start));
  }
  const double steps_per_tick = 100'000'000.0 / config.timestep_ns;
  return {{"render_ms", Median(times.render)},
          {"effects_ms", Median(times.effects)},
          {"physics_steps_per_s", steps_per_tick / (Median(times.physics) * 1e-3)},
          {"stereo_ms", Median(times.stereo)},
          {"extract_ms", Median(times.extract)},
          {"match_ms", Median(times.match)},
          {"ransac_ms", Median(times.ransac)},
          {"control_ms", Median(times.control)}};
}

}  // namespace vtrb::scenarios
