#include "localization/vo/visual_odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/util/input_error.h"
#include "tests/localization/vo_drift_util.h"

namespace vtrb::localization {
namespace {

using testing::MeasureDrift;
using testing::VoDrift;

TEST(VisualOdometry, DriftsLessThanTwoPercentOverTenMetresAtNoon) {
  const VoDrift drift = MeasureDrift({.from_m = 0.0, .to_m = 10.0}, "orb");
  EXPECT_GT(drift.distance_m, 9.0);
  EXPECT_EQ(drift.failures, 0);
  EXPECT_GT(drift.keyframes, 10);
  EXPECT_LT(drift.end_error_m, 0.02 * drift.distance_m);
}

/// StereoFeatures of `count` points in front of the vehicle with distinct descriptors.
StereoFeatures Landmarks(int count) {
  StereoFeatures features;
  features.features.kind = "sift";
  features.features.descriptors.create(count, 8, CV_32F);
  for (int i = 0; i < count; ++i) {
    features.features.keypoints.emplace_back(i, i);
    features.features.scores.push_back(1.0f);
    features.landmarks_vehicle.emplace_back(4.0 + 0.1 * i, -3.0 + 0.07 * (i % 50), 0.05 * (i % 7));
  }
  cv::RNG rng(5);
  rng.fill(features.features.descriptors, cv::RNG::UNIFORM, 0.0, 100.0);
  return features;
}

/// The same features seen from a vehicle at T_first_live.
StereoFeatures Moved(const StereoFeatures& features, const Pose3& T_first_live) {
  StereoFeatures moved = features;
  for (auto& p : moved.landmarks_vehicle) p = T_first_live.inverse() * p;
  return moved;
}

TEST(VisualOdometry, MakesKeyframesByDistanceAndHandlesFailureAtConstantVelocity) {
  const StereoFeatures scene = Landmarks(200);
  VisualOdometry vo({});
  const std::int64_t dt = 100'000'000;

  // Frame 0 is keyframe 0; 0.1 m steps keep it until the live frame is > 0.3 m away.
  VoUpdate update = vo.Track(0, scene);
  ASSERT_TRUE(update.keyframe);
  EXPECT_EQ(update.keyframe->index, 0);
  for (int step = 1; step <= 3; ++step) {
    update = vo.Track(step * dt, Moved(scene, PlanarPose(0.1 * step, 0, 0)));
    EXPECT_TRUE(update.tracked);
    EXPECT_EQ(update.inliers, 200);
    EXPECT_FALSE(update.keyframe) << step;
    EXPECT_NEAR(update.T_keyframe_live.translation().x(), 0.1 * step, 1e-9);
  }
  update = vo.Track(4 * dt, Moved(scene, PlanarPose(0.4, 0, 0)));
  ASSERT_TRUE(update.keyframe);
  EXPECT_EQ(update.keyframe->index, 1);
  EXPECT_NEAR(update.keyframe->T_previous_keyframe.translation().x(), 0.4, 1e-9);
  EXPECT_TRUE(update.T_keyframe_live.isApprox(Pose3::Identity()));

  // A frame with nothing to match: VO fails, predicts 0.1 m at constant velocity, re-keyframes.
  StereoFeatures blank = Landmarks(200);
  blank.features.descriptors.setTo(cv::Scalar(0.0f));
  update = vo.Track(5 * dt, blank);
  EXPECT_FALSE(update.tracked);
  ASSERT_TRUE(update.keyframe);
  EXPECT_TRUE(update.keyframe->after_failure);
  EXPECT_NEAR(update.T_previous_live.translation().x(), 0.1, 1e-9);
  EXPECT_NEAR(update.keyframe->T_previous_keyframe.translation().x(), 0.1, 1e-9);
  EXPECT_EQ(vo.failures(), 1);

  // A rotation over 3 degrees makes a keyframe too.
  VisualOdometry turning({});
  turning.Track(0, scene);
  EXPECT_FALSE(turning.Track(dt, Moved(scene, PlanarPose(0, 0, 0.04))).keyframe);
  EXPECT_TRUE(turning.Track(2 * dt, Moved(scene, PlanarPose(0, 0, 0.06))).keyframe);
}

TEST(VisualOdometry, PredictsAnUntrackedFrameWithTheWheelsMotionWhenGiven) {
  const StereoFeatures scene = Landmarks(200);
  StereoFeatures blank = Landmarks(200);
  blank.features.descriptors.setTo(cv::Scalar(0.0f));
  const std::int64_t dt = 100'000'000;
  const Pose3 wheels = PlanarPose(0.07, 0.01, 0.05);

  // A frame with nothing to match, the wheels' motion given: it is the prediction, not the
  // constant-velocity 0.1 m.
  VisualOdometry vo({});
  vo.Track(0, scene);
  vo.Track(dt, Moved(scene, PlanarPose(0.1, 0, 0)), wheels);
  VoUpdate update = vo.Track(2 * dt, blank, wheels);
  EXPECT_FALSE(update.tracked);
  EXPECT_TRUE(update.T_previous_live.isApprox(wheels, 1e-12));
  ASSERT_TRUE(update.keyframe);
  EXPECT_TRUE(update.keyframe->after_failure);
  // The new keyframe sits where the wheels moved it on from the last tracked frame.
  EXPECT_TRUE(update.keyframe->T_previous_keyframe.isApprox(PlanarPose(0.1, 0, 0) * wheels, 1e-9));
  EXPECT_EQ(vo.failures(), 1);

  // A frame it tracks keeps its own measured motion.
  VisualOdometry tracked({});
  tracked.Track(0, scene);
  update = tracked.Track(dt, Moved(scene, PlanarPose(0.1, 0, 0)), wheels);
  EXPECT_TRUE(update.tracked);
  EXPECT_NEAR(update.T_previous_live.translation().x(), 0.1, 1e-9);
  EXPECT_NEAR(YawOf(update.T_previous_live), 0.0, 1e-9);
}

TEST(VisualOdometry, TakesATrackedFrameTheWheelsContradictAsNotTracked) {
  const StereoFeatures scene = Landmarks(200);
  const std::int64_t dt = 100'000'000;
  VisualOdometry::Config config;
  config.odometry_check_m = 0.05;
  config.odometry_check_deg = 1.5;

  // The landmarks say 0.1 m; the wheels agree within 2 cm and 1 deg: tracked, VO's motion.
  VisualOdometry vo(config);
  vo.Track(0, scene);
  const Pose3 near = PlanarPose(0.085, 0.01, 0.015);
  VoUpdate update = vo.Track(dt, Moved(scene, PlanarPose(0.1, 0, 0)), near);
  EXPECT_TRUE(update.tracked);
  EXPECT_NEAR(update.T_previous_live.translation().x(), 0.1, 1e-9);

  // The landmarks say 0.5 m more; the wheels 0.08 m: the wheels' motion, a new keyframe.
  const Pose3 wheels = PlanarPose(0.08, 0.0, 0.0);
  update = vo.Track(2 * dt, Moved(scene, PlanarPose(0.6, 0, 0)), wheels);
  EXPECT_FALSE(update.tracked);
  EXPECT_TRUE(update.T_previous_live.isApprox(wheels, 1e-12));
  ASSERT_TRUE(update.keyframe);
  EXPECT_TRUE(update.keyframe->after_failure);
  EXPECT_EQ(vo.failures(), 1);

  // A turn of 3 deg the wheels do not see is contradicted too; without the check it is kept.
  for (const bool check : {true, false}) {
    VisualOdometry turning(check ? config : VisualOdometry::Config{});
    turning.Track(0, scene);
    update = turning.Track(dt, Moved(scene, PlanarPose(0.08, 0, 0.05)), wheels);
    EXPECT_EQ(update.tracked, !check);
  }
}

/// `scene` seen from T_first_live, but its last `still` landmarks stay where they were in the
/// vehicle frame: features that do not move in the image as the vehicle drives.
StereoFeatures MovedButStill(const StereoFeatures& scene, const Pose3& T_first_live, int still) {
  StereoFeatures moved = Moved(scene, T_first_live);
  const std::size_t first_still = scene.landmarks_vehicle.size() - still;
  for (std::size_t i = first_still; i < scene.landmarks_vehicle.size(); ++i) {
    moved.landmarks_vehicle[i] = scene.landmarks_vehicle[i];
  }
  return moved;
}

TEST(VisualOdometry, KeyframesForThinningTrackingOnlyPastAMinimumTravelMeasureItInFull) {
  // 30 matches (thin: under keyframe_inliers) of which 10 stay put, 0.08 m steps. Each frame's
  // 0.08 m is within twice RANSAC's 0.15 m tolerance, so one motion in between has all 30 as
  // inliers and the estimate is pulled short; a keyframe every frame adds up the short steps.
  // With keyframes for thinning only past 0.35 m, each is measured over 0.40 m, where the still
  // ones are outliers of every motion near the true one.
  const StereoFeatures scene = Landmarks(30);
  const std::int64_t dt = 100'000'000;
  for (const double thinning_m : {0.0, 0.35}) {
    // No keyframes by distance here: only the thinning ones.
    VisualOdometry vo({.keyframe_translation_m = 1.0, .thinning_keyframe_m = thinning_m});
    vo.Track(0, scene);
    double measured_m = 0.0;  // along the keyframes' edges
    int keyframes = 0;
    for (int step = 1; step <= 20; ++step) {
      const VoUpdate update =
          vo.Track(step * dt, MovedButStill(scene, PlanarPose(0.08 * step, 0, 0), 10));
      ASSERT_TRUE(update.tracked) << step;
      if (!update.keyframe) continue;
      ++keyframes;
      measured_m += update.keyframe->T_previous_keyframe.translation().x();
    }
    if (thinning_m == 0.0) {
      EXPECT_EQ(keyframes, 20);
      EXPECT_LT(measured_m, 0.85 * 1.6);  // of the 1.6 m driven
    } else {
      EXPECT_EQ(keyframes, 4);  // every 5 steps, 0.40 m
      EXPECT_NEAR(measured_m, 1.6, 1e-6);
    }
  }
}

TEST(VisualOdometry, WithOdometryScaleTheWheelsGiveTheDistanceAndVoTheDirection) {
  const StereoFeatures scene = Landmarks(30);
  const std::int64_t dt = 100'000'000;
  const Pose3 step = PlanarPose(0.08, 0, 0);  // what the wheels measure each frame
  // With matches that stay put (above) VO's motion is off in length and direction; scaled to
  // the wheels', the keyframes' lengths add up to the distance driven.
  VisualOdometry vo({.odometry_scale = true});
  vo.Track(0, scene, step);
  double measured_m = 0.0;
  for (int i = 1; i <= 20; ++i) {
    const VoUpdate update =
        vo.Track(i * dt, MovedButStill(scene, PlanarPose(0.08 * i, 0, 0), 10), step);
    ASSERT_TRUE(update.tracked);
    ASSERT_TRUE(update.keyframe);  // thin tracking: every frame
    measured_m += update.keyframe->T_previous_keyframe.translation().norm();
  }
  EXPECT_NEAR(measured_m, 1.6, 1e-9);

  // The direction is VO's: a sideways drift the wheels do not see is kept, at the wheels' length.
  const StereoFeatures many = Landmarks(200);
  VisualOdometry sideways({.odometry_scale = true});
  sideways.Track(0, many, step);
  const VoUpdate update = sideways.Track(dt, Moved(many, PlanarPose(0.06, 0.03, 0)), step);
  ASSERT_TRUE(update.tracked);
  const Eigen::Vector3d t = update.T_keyframe_live.translation();
  EXPECT_NEAR(t.norm(), 0.08, 1e-9);
  EXPECT_NEAR(t.y() / t.x(), 0.5, 1e-9);
  // Over frames that make no keyframe the wheels' motions compose since the keyframe, and a
  // failure (a new keyframe) starts them again: the landmarks say 0.04 m a frame, the wheels
  // 0.05 m and a turn of 0.1 rad.
  const Pose3 wheel_step = PlanarPose(0.05, 0, 0.1);
  VisualOdometry composing({.odometry_check_m = 0.2, .odometry_scale = true});
  composing.Track(0, many, wheel_step);
  Pose3 wheels = Pose3::Identity();
  for (int i = 1; i <= 3; ++i) {
    const VoUpdate tracked =
        composing.Track(i * dt, Moved(many, PlanarPose(0.04 * i, 0, 0)), wheel_step);
    ASSERT_TRUE(tracked.tracked);
    ASSERT_FALSE(tracked.keyframe);
    wheels = wheels * wheel_step;
    EXPECT_NEAR(tracked.T_keyframe_live.translation().norm(), wheels.translation().norm(), 1e-9)
        << i;
  }
  EXPECT_LT(wheels.translation().norm(), 0.1497);  // the chord of the turn, not 3 x 0.05
  // A jump of 0.5 m the wheels contradict: a failure, and this frame the new keyframe.
  const VoUpdate jump = composing.Track(4 * dt, Moved(many, PlanarPose(0.62, 0, 0)), wheel_step);
  ASSERT_FALSE(jump.tracked);
  ASSERT_TRUE(jump.keyframe);
  const VoUpdate after = composing.Track(5 * dt, Moved(many, PlanarPose(0.66, 0, 0)), wheel_step);
  ASSERT_TRUE(after.tracked);
  EXPECT_NEAR(after.T_keyframe_live.translation().norm(), 0.05, 1e-9);  // one step since it

  // Without the wheels' motion, nothing to scale to: VO's own.
  VisualOdometry alone({.odometry_scale = true});
  alone.Track(0, many);
  EXPECT_NEAR(
      alone.Track(dt, Moved(many, PlanarPose(0.06, 0.03, 0))).T_keyframe_live.translation().norm(),
      std::hypot(0.06, 0.03), 1e-9);
}

TEST(VisualOdometry, WithOdometryYawTheHeadingIsTheOdometrysAndTheRestVos) {
  const StereoFeatures many = Landmarks(200);
  const std::int64_t dt = 100'000'000;
  // The landmarks say 0.05 m ahead, 0.01 m left and a turn of 0.01 rad a frame with a small roll;
  // the odometry (a gyro's heading) says 0.006 rad a frame.
  Pose3 vo_step = PlanarPose(0.05, 0.01, 0.01);
  vo_step.linear() = vo_step.linear() * Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX());
  const Pose3 odometry_step = PlanarPose(0.05, 0.0, 0.006);
  VisualOdometry vo({.odometry_yaw = true});
  vo.Track(0, many, odometry_step);
  Pose3 truth = Pose3::Identity();
  for (int i = 1; i <= 3; ++i) {
    truth = truth * vo_step;
    const VoUpdate update = vo.Track(i * dt, Moved(many, truth), odometry_step);
    ASSERT_TRUE(update.tracked);
    ASSERT_FALSE(update.keyframe);
    // The heading since the keyframe is the odometry's composed steps; position and tilt VO's.
    EXPECT_NEAR(YawOf(update.T_keyframe_live), 0.006 * i, 1e-6) << i;
    EXPECT_NEAR((update.T_keyframe_live.translation() - truth.translation()).norm(), 0.0, 1e-6);
    const Eigen::Vector3d up = update.T_keyframe_live.linear().col(2);
    EXPECT_NEAR(std::acos(up.z()), std::acos(truth.linear().col(2).z()), 1e-6) << i;
  }
  // Without the odometry's motion: VO's own heading.
  VisualOdometry alone({.odometry_yaw = true});
  alone.Track(0, many);
  EXPECT_NEAR(YawOf(alone.Track(dt, Moved(many, vo_step)).T_keyframe_live), 0.01, 1e-6);
}

TEST(VisualOdometry, RejectsBadSettingsNamingTheField) {
  try {
    VisualOdometry({.failure_inliers = 60});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe_inliers"), std::string::npos);
  }
  try {
    VisualOdometry({.thinning_keyframe_m = -0.1});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thinning_keyframe_m"), std::string::npos);
  }
  try {
    VisualOdometry({.odometry_check_m = -0.1});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("odometry_check_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace vtrb::localization
