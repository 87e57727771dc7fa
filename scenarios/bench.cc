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

}  // namespace

std::map<std::string, double> RunBench(const BenchRequest& request) {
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
  // The front end as a scenario with these features and its other settings at their defaults
  // runs it (an unknown or unbuilt kind throws here, before the world is made).
  const Scenario defaults;
  const localization::StereoFrontEnd::Config front_end_config{
      .vo = {.kind = request.features,
             .max_features = request.max_features,
             .model = request.model,
             .learned_input_divisor = request.learned_input_divisor,
             .learned_keypoint_window = request.learned_keypoint_window,
             .learned_white_balance = defaults.learned_white_balance},
      .keypoints_with_depth = defaults.keypoints_with_depth};

  // A world with the camera at the requested size (focal length scaled with the width).
  sim::World::Config config;
  config.rig.width = request.width;
  config.rig.height = request.height;
  config.rig.focal_px *= request.width / 512.0;
  localization::StereoFrontEnd front_end(robot::StereoRig(config.rig), front_end_config);
  const scenes::GeneratedWorld generated = LoadAndGenerateWorld(request.scene, request.work_dir);
  sim::World world(generated, config);
  world.PlaceOnRoute(0.0);
  const localization::VisualOdometry::Config vo;  // matching and RANSAC as VO runs them
  const localization::DescriptorMatcher matcher(vo.matcher);
  const localization::RansacPoseEstimator ransac(vo.ransac);
  const sim::SceneLighting scene_lighting({});
  const sim::LocalDateTime noon_start = sim::ParseLocalDateTime("2021-08-03 12:00");
  sim::StereoCamera camera(world, {.renderer = request.renderer});

  // Drive along the route, rendering at 10 Hz; time the physics, the render, the camera stage
  // (the lighting update for the frame's time, the sun's place and occlusion, then the camera)
  // and the front end (stereo, features, frame-to-frame matching and RANSAC, as VO runs them)
  // separately.
  std::vector<double> render_ms;
  std::vector<double> physics_ms;
  std::vector<double> effects_ms;
  std::vector<double> stereo_ms;
  std::vector<double> extract_ms;
  std::vector<double> match_ms;
  std::vector<double> ransac_ms;
  world.SetTwist({.linear_mps = 0.8, .angular_radps = 0.0});
  camera.Capture(world, scene_lighting.At(noon_start));  // warm-up: first use compiles shaders
  std::optional<localization::StereoFeatures> previous;
  // The controller on the world's route (world frame), as the runner drives it at 10 Hz.
  const controller::TaughtPath path(generated.route.points(), {});
  controller::LocalPathBuilder local_path(path, {});
  const std::unique_ptr<controller::PathTracker> tracker = controller::MakeTracker({});
  std::vector<double> control_ms;
  for (int i = 0; i < request.frames; ++i) {
    auto start = std::chrono::steady_clock::now();
    world.StepFor(100'000'000);
    physics_ms.push_back(MillisecondsSince(start));

    start = std::chrono::steady_clock::now();
    const sim::Lighting lighting = scene_lighting.At(noon_start, world.t_ns());
    const double lighting_ms = MillisecondsSince(start);
    const robot::StereoFrame frame = camera.Capture(world, lighting);
    render_ms.push_back(camera.last_timing().render_ms);
    effects_ms.push_back(lighting_ms + camera.last_timing().camera_ms);

    // Stereo disparity, then features of the left image lifted to 3D, as the closed loop does.
    localization::StereoFeatures live = front_end.Process(frame);
    stereo_ms.push_back(front_end.last_timing().stereo_ms);
    extract_ms.push_back(front_end.last_timing().extract_ms);

    // Matching against the previous frame, then RANSAC on the matched landmarks.
    if (previous) {
      start = std::chrono::steady_clock::now();
      const localization::Matches matches = matcher.Match(live.features, previous->features);
      match_ms.push_back(MillisecondsSince(start));
      std::vector<Eigen::Vector3d> source;
      std::vector<Eigen::Vector3d> target;
      std::vector<double> weights;
      for (const localization::Match& match : matches) {
        source.push_back(live.landmarks_vehicle[match.query]);
        target.push_back(previous->landmarks_vehicle[match.train]);
        weights.push_back(localization::RangeWeight(source.back(), target.back()));
      }
      start = std::chrono::steady_clock::now();
      ransac.Estimate(source, target, weights);
      ransac_ms.push_back(MillisecondsSince(start));
    }
    previous = std::move(live);

    // The tracker's command for the current pose.
    start = std::chrono::steady_clock::now();
    tracker->Update(local_path.Build(world.T_world_vehicle()));
    control_ms.push_back(MillisecondsSince(start));
  }
  const double steps_per_tick = 100'000'000.0 / config.timestep_ns;
  return {{"render_ms", Median(render_ms)},
          {"effects_ms", Median(effects_ms)},
          {"physics_steps_per_s", steps_per_tick / (Median(physics_ms) * 1e-3)},
          {"stereo_ms", Median(stereo_ms)},
          {"extract_ms", Median(extract_ms)},
          {"match_ms", Median(match_ms)},
          {"ransac_ms", Median(ransac_ms)},
          {"control_ms", Median(control_ms)}};
}

}  // namespace vtrb::scenarios
