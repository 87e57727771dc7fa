#pragma once
// Helpers for the localization tests that drive the simulated Grizzly through the shipped
// proving_ground world at noon and run the stereo front end on the rendered frames.

#include <cmath>
#include <functional>
#include <memory>

#include "localization/features/extractor_factory.h"
#include "localization/stereo/stereo_features.h"
#include "localization/stereo/stereo_matcher.h"
#include "scenes/world.h"
#include "sim/daylight.h"
#include "sim/stereo_renderer.h"
#include "sim/sun.h"
#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace vtrb::localization::testing {

/// The proving_ground world, a renderer and noon light (3 August 2021, Toronto).
struct NoonWorld {
  explicit NoonWorld(const std::filesystem::path& dir)
      : world(scenes::GenerateWorld(
                  scenes::LoadWorldDescription(scenes::ResolveWorldFile("proving_ground")), dir),
              {}),
        renderer(world, {}),
        noon(sim::DaylightLighting(
            sim::ComputeSunPosition({43.7822, -79.4661, -4.0},
                                    sim::ParseLocalDateTime("2021-08-03 12:00")),
            {})) {}

  sim::World world;
  sim::StereoRenderer renderer;
  sim::Lighting noon;
};

/// Stereo front end: SGBM disparity, features, landmarks in the vehicle frame.
struct FrontEnd {
  FrontEnd(const robot::StereoRig& rig, const FeatureExtractorConfig& features)
      : rig(rig), stereo(rig, {}), extractor(MakeFeatureExtractor(features)) {}

  StereoFeatures Process(const robot::StereoFrame& frame) const {
    const DisparityMap disparity = stereo.Match(frame.left, frame.right);
    return MakeStereoFeatures(extractor->Extract(frame.left), disparity, stereo, rig);
  }

  robot::StereoRig rig;
  StereoMatcher stereo;
  std::unique_ptr<FeatureExtractor> extractor;
};

/// A drive along the world's route, `offset_m` to its left, from `from_m` to `to_m` of arc length.
struct Drive {
  double from_m = 0.0;
  double to_m = 10.0;
  double offset_m = 0.0;  ///< lateral offset from the route, positive = left
  double speed_mps = 1.0;
  std::int64_t frame_period_ns = 200'000'000;  ///< camera period (5 Hz)
};

/// Drives the vehicle with pure pursuit on ground truth (the human of the teach run) and calls
/// `on_frame` with each rendered frame and the ground-truth T_world_vehicle at its capture.
inline void DriveAlongRoute(
    NoonWorld& noon_world, const Drive& drive,
    const std::function<void(const robot::StereoFrame&, const Pose3&)>& on_frame) {
  sim::World& world = noon_world.world;
  const scenes::Route& route = world.route();

  // The offset route's point and heading at arc length s.
  auto offset_point = [&](double s) {
    const double heading = route.HeadingAt(s);
    return Eigen::Vector2d(route.PointAt(s) +
                           drive.offset_m * Eigen::Vector2d(-std::sin(heading), std::cos(heading)));
  };

  // Start on the offset route, at rest.
  const Eigen::Vector2d start = offset_point(drive.from_m);
  world.PlaceVehicle(start.x(), start.y(), route.HeadingAt(drive.from_m));
  double s = drive.from_m;
  const std::int64_t control_period_ns = 100'000'000;
  std::int64_t next_frame_ns = 0;
  while (true) {
    // Progress along the route: the nearest arc length a little behind to ahead of the last.
    const Pose3 T_world_vehicle = world.T_world_vehicle();
    const Eigen::Vector2d position = T_world_vehicle.translation().head<2>();
    double best = s;
    for (double candidate = s - 0.5; candidate <= s + 1.5; candidate += 0.02) {
      if ((offset_point(candidate) - position).squaredNorm() <
          (offset_point(best) - position).squaredNorm()) {
        best = candidate;
      }
    }
    s = std::max(s, best);
    if (s >= drive.to_m) break;

    // A frame at the camera rate.
    if (world.t_ns() >= next_frame_ns) {
      on_frame(noon_world.renderer.Render(world, noon_world.noon), T_world_vehicle);
      next_frame_ns += drive.frame_period_ns;
    }

    // Pure pursuit towards a point 1.5 m ahead on the offset route.
    const double lookahead_m = 1.5;
    const Eigen::Vector3d goal(offset_point(s + lookahead_m).x(), offset_point(s + lookahead_m).y(),
                               T_world_vehicle.translation().z());
    const Eigen::Vector3d goal_vehicle = T_world_vehicle.inverse() * goal;
    const double alpha = std::atan2(goal_vehicle.y(), goal_vehicle.x());
    world.SetTwist({.linear_mps = drive.speed_mps,
                    .angular_radps = 2.0 * drive.speed_mps * std::sin(alpha) / lookahead_m});
    world.StepFor(std::min(control_period_ns, next_frame_ns - world.t_ns()));
  }
  world.SetTwist({});
}

}  // namespace vtrb::localization::testing
