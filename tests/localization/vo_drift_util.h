#pragma once
// VO drift over a ground-truth drive in the simulator, shared by the fast and slow VO tests.

#include <cstdio>
#include <string>

#include "localization/vo/visual_odometry.h"
#include "tests/localization/sim_drive_util.h"

namespace vtrb::localization::testing {

/// Result of VO over a ground-truth drive.
struct VoDrift {
  double distance_m = 0.0;   ///< ground-truth distance driven
  double end_error_m = 0.0;  ///< |estimated - true| position of the last frame, first frame's frame
  int frames = 0;
  int keyframes = 0;
  int failures = 0;
  int min_inliers = 1 << 30;
};

/// Runs VO over `drive` at noon in proving_ground and compares the chained estimate with ground
/// truth, both expressed in the first frame's vehicle frame.
inline VoDrift MeasureDrift(const Drive& drive, const std::string& features) {
  NoonWorld noon(sim::testing::TestDir());
  const FrontEnd front_end(noon.world.rig(), {.kind = features, .max_features = 1000});
  VisualOdometry vo({});
  VoDrift drift;
  Pose3 T_first_keyframe = Pose3::Identity();
  Pose3 T_world_first = Pose3::Identity();
  Pose3 T_first_live_estimated = Pose3::Identity();
  Pose3 T_first_live_true = Pose3::Identity();
  Eigen::Vector3d previous_position = Eigen::Vector3d::Zero();
  DriveAlongRoute(noon, drive, [&](const robot::StereoFrame& frame, const Pose3& T_world_vehicle) {
    // VO on the frame; chain the keyframes.
    const VoUpdate update = vo.Track(frame.t_ns, front_end.Process(frame));
    if (update.keyframe) {
      T_first_keyframe = T_first_keyframe * update.keyframe->T_previous_keyframe;
      ++drift.keyframes;
    }
    if (drift.frames == 0) T_world_first = T_world_vehicle;
    if (drift.frames > 0) {
      drift.min_inliers = std::min(drift.min_inliers, update.inliers);
      drift.distance_m += (T_world_vehicle.translation() - previous_position).norm();
    }
    previous_position = T_world_vehicle.translation();
    drift.failures += !update.tracked;
    ++drift.frames;
    T_first_live_estimated = T_first_keyframe * update.T_keyframe_live;
    T_first_live_true = T_world_first.inverse() * T_world_vehicle;
  });
  drift.end_error_m =
      (T_first_live_estimated.translation() - T_first_live_true.translation()).norm();
  std::printf(
      "vo %s: %.1f m driven, %d frames, %d keyframes, %d failures, min inliers %d, "
      "end error %.3f m = %.2f %%\n",
      features.c_str(), drift.distance_m, drift.frames, drift.keyframes, drift.failures,
      drift.min_inliers, drift.end_error_m, 100.0 * drift.end_error_m / drift.distance_m);
  return drift;
}

}  // namespace vtrb::localization::testing
