#include "localization/navigator/navigator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "robot/util/input_error.h"
#include "tests/localization/sim_drive_util.h"

namespace vtrb::localization {
namespace {

using testing::Drive;
using testing::DriveAlongRoute;
using testing::FrontEnd;
using testing::NoonWorld;

/// A teach run without features along `poses` (T_previous_new from consecutive poses).
PoseGraph PathOnlyMap(const std::vector<Pose3>& T_map_vertex) {
  PoseGraph map;
  for (std::size_t i = 0; i < T_map_vertex.size(); ++i) {
    const Pose3 T_previous_new =
        i == 0 ? Pose3::Identity() : T_map_vertex[i - 1].inverse() * T_map_vertex[i];
    map.AddKeyframe(PoseGraph::kTeachRun, static_cast<std::int64_t>(i), {}, T_previous_new);
  }
  return map;
}

TEST(Navigator, RelatesAPoseToTheTaughtPath) {
  // Taught: 10 m straight along +x, then a left arc of radius 5 m.
  std::vector<Pose3> poses;
  for (int i = 0; i <= 33; ++i) poses.push_back(PlanarPose(0.3 * i, 0.0, 0.0));
  const double radius = 5.0;
  for (int i = 1; i <= 40; ++i) {
    const double angle = 0.06 * i;
    poses.push_back(
        PlanarPose(9.9 + radius * std::sin(angle), radius * (1 - std::cos(angle)), angle));
  }
  const PoseGraph map = PathOnlyMap(poses);
  const Navigator navigator(map, robot::StereoRig({}), {});

  // On the straight, 0.4 m left of it and turned 0.1 rad to the right.
  PathState state = navigator.Relate(PlanarPose(4.0, 0.4, -0.1));
  EXPECT_NEAR(state.distance_along_m, 4.0, 1e-9);
  EXPECT_NEAR(state.lateral_error_m, 0.4, 1e-9);
  EXPECT_NEAR(state.heading_error_rad, -0.1, 1e-9);
  EXPECT_NEAR(state.curvature_per_m, 0.0, 1e-9);
  // Right of the path is negative.
  EXPECT_NEAR(navigator.Relate(PlanarPose(2.0, -0.25, 0.0)).lateral_error_m, -0.25, 1e-9);

  // In the arc: curvature 1 / radius (chords of the sampled arc), inside the bend is left.
  const double angle = 1.2;
  const Pose3 on_arc = PlanarPose(9.9 + (radius - 0.3) * std::sin(angle),
                                  radius - (radius - 0.3) * std::cos(angle), angle + 0.05);
  state = navigator.Relate(on_arc);
  EXPECT_NEAR(state.curvature_per_m, 1.0 / radius, 0.01);
  EXPECT_NEAR(state.lateral_error_m, 0.3, 0.01);
  EXPECT_NEAR(state.heading_error_rad, 0.05, 0.03);
  EXPECT_NEAR(state.distance_along_m, 9.9 + radius * angle, 0.05);
}

TEST(Navigator, RejectsAMapWithoutATaughtPath) {
  EXPECT_THROW(Navigator(PoseGraph(), robot::StereoRig({}), {}), InputError);
  EXPECT_THROW(Navigator(PathOnlyMap({Pose3::Identity()}), robot::StereoRig({}), {}), InputError);
}

/// Features of a scene of `count` landmarks ahead of the vehicle (vehicle frame), with random
/// descriptors drawn from `seed`, as seen from `T_scene_vehicle` (keypoints where the default rig
/// projects them, so that guided matching finds them too).
StereoFeatures SceneFeatures(int count, std::uint64_t seed, const Pose3& T_scene_vehicle) {
  const robot::StereoRig rig({});
  StereoFeatures features;
  features.features.kind = "sift";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ahead(3.0, 15.0);
  std::uniform_real_distribution<double> side(-4.0, 4.0);
  std::uniform_real_distribution<double> up(0.0, 2.0);
  for (int i = 0; i < count; ++i) {
    features.landmarks_vehicle.push_back(T_scene_vehicle.inverse() *
                                         Eigen::Vector3d(ahead(rng), side(rng), up(rng)));
    const auto pixel = rig.ProjectVehicle(features.landmarks_vehicle.back());
    features.features.keypoints.emplace_back(pixel ? pixel->u : -1.0, pixel ? pixel->v : -1.0);
    features.features.scores.push_back(1.0f);
  }
  features.features.descriptors.create(count, 16, CV_32F);
  cv::RNG descriptor_rng(seed);
  descriptor_rng.fill(features.features.descriptors, cv::RNG::UNIFORM, 0.0, 100.0);
  return features;
}

TEST(Navigator, CountsFailuresAndTheDistanceDrivenOnVoUntilItLocalizesAgain) {
  // Taught: three vertices 0.3 m apart along +x, all seeing the same scene.
  PoseGraph map;
  for (int i = 0; i < 3; ++i) {
    map.AddKeyframe(PoseGraph::kTeachRun, i, SceneFeatures(200, 1, PlanarPose(0.3 * i, 0, 0)),
                    i == 0 ? Pose3::Identity() : PlanarPose(0.3, 0, 0));
  }
  Navigator navigator(map, robot::StereoRig({}), {});
  navigator.Start(Pose3::Identity());

  // Two live keyframes of an unknown scene: both attempts fail, the estimate runs on VO.
  for (int k = 1; k <= 2; ++k) {
    VoUpdate vo;
    vo.T_previous_live = PlanarPose(0.2, 0, 0);
    vo.keyframe = KeyframeEvent{.index = k,
                                .T_previous_keyframe = PlanarPose(0.2, 0, 0),
                                .features = SceneFeatures(200, 99 + k, Pose3::Identity())};
    const NavigatorUpdate update = navigator.Update(vo);
    ASSERT_TRUE(update.localization);
    EXPECT_FALSE(update.localization->success);
    EXPECT_FALSE(update.state.localized);
  }
  EXPECT_EQ(navigator.state().attempts, 2);
  EXPECT_EQ(navigator.state().failures, 2);
  EXPECT_NEAR(navigator.state().vo_distance_since_localization_m, 0.4, 1e-9);
  EXPECT_NEAR(navigator.state().distance_along_m, 0.4, 1e-9);

  // The taught scene again, seen 0.25 m left of vertex 2: localized, VO distance reset.
  VoUpdate vo;
  vo.T_previous_live = PlanarPose(0.2, 0, 0);
  vo.keyframe = KeyframeEvent{.index = 3,
                              .T_previous_keyframe = PlanarPose(0.2, 0, 0),
                              .features = SceneFeatures(200, 1, PlanarPose(0.6, 0.25, 0.0))};
  const NavigatorUpdate update = navigator.Update(vo);
  ASSERT_TRUE(update.localization);
  EXPECT_TRUE(update.localization->success);
  EXPECT_EQ(update.localization->vertex.index, 2u);
  EXPECT_EQ(update.localization->inliers, 200);
  EXPECT_TRUE(update.state.localized);
  EXPECT_EQ(update.state.attempts, 3);
  EXPECT_EQ(update.state.failures, 2);
  EXPECT_EQ(update.state.vo_distance_since_localization_m, 0.0);
  EXPECT_NEAR(update.state.lateral_error_m, 0.25, 1e-6);
  EXPECT_NEAR(update.state.distance_along_m, 0.6, 1e-6);
}

/// Taught: ten vertices 0.3 m apart along +x, vertex i seeing its own scene (seed 10 + i).
PoseGraph TenVertexMap() {
  PoseGraph map;
  for (int i = 0; i < 10; ++i) {
    map.AddKeyframe(PoseGraph::kTeachRun, i, SceneFeatures(200, 10 + i, PlanarPose(0.3 * i, 0, 0)),
                    i == 0 ? Pose3::Identity() : PlanarPose(0.3, 0, 0));
  }
  return map;
}

/// A live keyframe that VO puts 0.3 m on, with `features`.
NavigatorUpdate KeyframeWith(Navigator& navigator, int index, const StereoFeatures& features) {
  VoUpdate vo;
  vo.T_previous_live = PlanarPose(0.3, 0, 0);
  vo.keyframe = KeyframeEvent{
      .index = index, .T_previous_keyframe = PlanarPose(0.3, 0, 0), .features = features};
  return navigator.Update(vo);
}

/// A live keyframe that VO puts 0.3 m on, seeing scene `seed` from `T_scene_live`.
NavigatorUpdate KeyframeOn(Navigator& navigator, int index, int seed, const Pose3& T_scene_live) {
  return KeyframeWith(navigator, index, SceneFeatures(200, seed, T_scene_live));
}

/// Starts `navigator` at 0.3 m on TenVertexMap: localized at 0.6 m, then a keyframe of an unknown
/// scene (a failure); on VO, 0.3 m a keyframe.
void LocalizedThenFailed(Navigator& navigator) {
  navigator.Start(PlanarPose(0.3, 0, 0));
  EXPECT_TRUE(KeyframeOn(navigator, 1, 12, PlanarPose(0.6, 0, 0)).state.localized);
  EXPECT_FALSE(KeyframeOn(navigator, 2, 99, Pose3::Identity()).localization->success);
}

TEST(Navigator, RefusesALocalizationFarFromTheVoPrior) {
  const PoseGraph map = TenVertexMap();
  Navigator navigator(map, robot::StereoRig({}), {});
  navigator.Start(PlanarPose(0.3, 0, 0));
  auto keyframe = [&](int index, int vertex, const Pose3& T_scene_live) {
    return KeyframeOn(navigator, index, 10 + vertex, T_scene_live);
  };

  // First at vertex 2, as VO says: localized.
  NavigatorUpdate update = keyframe(1, 2, PlanarPose(0.6, 0.0, 0.0));
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.state.localized);

  // VO says vertex 3, but the features say 0.8 m further on, at vertex 5 (a place that looks
  // alike): the match succeeds and is refused; the estimate stays on VO.
  update = keyframe(2, 5, PlanarPose(1.7, 0.0, 0.0));
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.state.localized);
  EXPECT_EQ(update.state.refused, 1);
  EXPECT_EQ(update.state.failures, 1);
  EXPECT_NEAR(update.state.distance_along_m, 0.9, 1e-6);

  // A correction of 0.1 m sideways agrees with the prior: localized.
  update = keyframe(3, 4, PlanarPose(1.2, 0.1, 0.0));
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.lateral_error_m, 0.1, 1e-6);
  EXPECT_EQ(update.state.refused, 1);

  // Three far ones in a row (VO, not the features, is wrong now): the first refused; the second
  // refused too, as it does not follow from the first by VO's 0.3 m (0.2 m off); the third
  // follows from the second and is taken.
  update = keyframe(4, 8, PlanarPose(2.4, 0.1, 0.0));
  EXPECT_TRUE(update.refused);
  update = keyframe(5, 8, PlanarPose(2.5, 0.1, 0.0));
  EXPECT_TRUE(update.refused);
  update = keyframe(6, 9, PlanarPose(2.8, 0.1, 0.0));
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.T_map_vehicle.translation().x(), 2.8, 1e-6);
  EXPECT_EQ(update.state.refused, 3);

  // With the check off, the far match moves the estimate.
  Navigator unchecked(map, robot::StereoRig({}), {.prior_check = {.max_correction_m = -1.0}});
  unchecked.Start(PlanarPose(0.3, 0, 0));
  ASSERT_TRUE(KeyframeOn(unchecked, 1, 12, PlanarPose(0.6, 0.0, 0.0)).state.localized);
  update = KeyframeOn(unchecked, 1, 15, PlanarPose(1.7, 0.0, 0.0));
  EXPECT_FALSE(update.refused);
  EXPECT_NEAR(update.state.distance_along_m, 1.7, 1e-6);
}

TEST(Navigator, AConfirmationDistanceMakesTheFirstAndRefusedLocalizationsWaitForAgreement) {
  const PoseGraph map = TenVertexMap();
  Navigator navigator(map, robot::StereoRig({}), {.prior_check = {.reacquire_distance_m = 0.5}});
  navigator.Start(Pose3::Identity());
  auto keyframe = [&](int index, int vertex, const Pose3& T_scene_live) {
    return KeyframeOn(navigator, index, 10 + vertex, T_scene_live);
  };

  // The first localization waits: one 0.3 m on agrees but is not far enough; 0.6 m on is taken.
  NavigatorUpdate update = keyframe(1, 1, PlanarPose(0.3, 0.05, 0.0));
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.state.localized);
  EXPECT_NEAR(update.state.lateral_error_m, 0.0, 1e-9);  // still the start guess moved by VO
  update = keyframe(2, 2, PlanarPose(0.6, 0.05, 0.0));
  EXPECT_TRUE(update.refused);
  update = keyframe(3, 3, PlanarPose(0.9, 0.05, 0.0));
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.reacquired);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.lateral_error_m, 0.05, 1e-6);
  EXPECT_EQ(update.state.refused, 2);

  // A far one (VO wrong now) is refused and waits, through a plain failure, until one 0.6 m on
  // agrees with it.
  update = keyframe(4, 7, PlanarPose(2.1, 0.05, 0.0));
  EXPECT_TRUE(update.refused);
  update = KeyframeOn(navigator, 5, 99, Pose3::Identity());
  ASSERT_TRUE(update.localization);
  EXPECT_FALSE(update.localization->success);
  update = keyframe(6, 9, PlanarPose(2.7, 0.05, 0.0));
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.reacquired);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.T_map_vehicle.translation().x(), 2.7, 1e-6);
  EXPECT_EQ(update.state.refused, 3);

  // A first localization that later ones contradict is never taken.
  Navigator second(map, robot::StereoRig({}), {.prior_check = {.reacquire_distance_m = 0.5}});
  second.Start(Pose3::Identity());
  EXPECT_TRUE(KeyframeOn(second, 1, 14, PlanarPose(1.2, 0.0, 0.0)).refused);  // wrong: VO 0.3 m
  EXPECT_TRUE(KeyframeOn(second, 2, 12, PlanarPose(0.6, 0.0, 0.0)).refused);  // disagrees
  EXPECT_TRUE(KeyframeOn(second, 3, 13, PlanarPose(0.9, 0.0, 0.0)).refused);  // 0.3 m on
  update = KeyframeOn(second, 4, 14, PlanarPose(1.2, 0.0, 0.0));              // 0.6 m on
  EXPECT_FALSE(update.refused);
  EXPECT_NEAR(update.state.distance_along_m, 1.2, 1e-6);

  // A wrong one in between does not end the wait: the right one 0.6 m on confirms the first.
  Navigator noisy(map, robot::StereoRig({}), {.prior_check = {.reacquire_distance_m = 0.5}});
  noisy.Start(Pose3::Identity());
  EXPECT_TRUE(KeyframeOn(noisy, 1, 11, PlanarPose(0.3, 0.05, 0.0)).refused);
  EXPECT_TRUE(KeyframeOn(noisy, 2, 15, PlanarPose(1.5, 0.0, 0.0)).refused);  // wrong: VO 0.6 m
  update = KeyframeOn(noisy, 3, 13, PlanarPose(0.9, 0.05, 0.0));
  EXPECT_FALSE(update.refused);
  EXPECT_NEAR(update.state.distance_along_m, 0.9, 1e-6);

  // Without it, the first is taken as it comes, and a plain failure ends the wait.
  Navigator plain(map, robot::StereoRig({}), {});
  plain.Start(Pose3::Identity());
  EXPECT_FALSE(KeyframeOn(plain, 1, 11, PlanarPose(0.3, 0.05, 0.0)).refused);
  EXPECT_TRUE(KeyframeOn(plain, 2, 15, PlanarPose(1.5, 0.0, 0.0)).refused);  // VO: 0.6 m
  EXPECT_FALSE(KeyframeOn(plain, 3, 99, Pose3::Identity()).localization->success);
  EXPECT_TRUE(KeyframeOn(plain, 4, 17, PlanarPose(2.1, 0.0, 0.0)).refused);  // agrees, too late
}

TEST(Navigator, BoundsAReacquisitionByWhatVoCanHaveDrifted) {
  const PoseGraph map = TenVertexMap();
  // Localized at 0.6 m, then a keyframe of an unknown scene, then two keyframes that agree with
  // each other through VO's 0.3 m but put the vehicle `ahead` metres in front of the prior,
  // turned by `turn_deg`: the first is refused; what becomes of the second is returned.
  auto drive = [&](const PriorCheckConfig& check, double ahead, double turn_deg) {
    Navigator navigator(map, robot::StereoRig({}), {.prior_check = check});
    navigator.Start(PlanarPose(0.3, 0, 0));
    EXPECT_TRUE(KeyframeOn(navigator, 1, 12, PlanarPose(0.6, 0, 0)).state.localized);
    EXPECT_FALSE(KeyframeOn(navigator, 2, 99, Pose3::Identity()).state.localized);
    const double turn = turn_deg * std::numbers::pi / 180.0;
    const Pose3 first = PlanarPose(1.2 + ahead, 0.0, turn);
    const Pose3 second = first * PlanarPose(0.3, 0.0, 0.0);
    const int vertex = static_cast<int>(std::lround((1.2 + ahead) / 0.3));
    const NavigatorUpdate refused = KeyframeOn(navigator, 3, 10 + vertex, first);
    EXPECT_TRUE(refused.localization && refused.localization->success);
    EXPECT_TRUE(refused.refused);
    return KeyframeOn(navigator, 4, 11 + vertex, second);
  };
  // 0.9 m ahead: a reacquisition without the bound; beyond 0.6 m + 5% of 0.9 m on VO with it,
  // and within 1.0 m.
  EXPECT_FALSE(drive({}, 0.9, 0.0).refused);
  NavigatorUpdate update = drive({.reacquire_max_m = 0.6}, 0.9, 0.0);
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.state.localized);
  update = drive({.reacquire_max_m = 1.0}, 0.9, 0.0);
  EXPECT_FALSE(update.refused);
  EXPECT_NEAR(update.state.T_map_vehicle.translation().x(), 2.4, 1e-6);
  // Turned by 8 deg, 0.3 m ahead: beyond a 6 deg turn bound, within the default 10 deg.
  EXPECT_FALSE(drive({}, 0.3, 8.0).refused);
  EXPECT_TRUE(drive({.reacquire_max_m = 1.0, .reacquire_max_deg = 6.0}, 0.3, 8.0).refused);
  update = drive({.reacquire_max_m = 1.0}, 0.3, 8.0);
  EXPECT_FALSE(update.refused);
  EXPECT_NEAR(update.state.heading_error_rad, 8.0 * std::numbers::pi / 180.0, 1e-3);
  // The first localization of a repeat is not bounded: started 0.9 m behind, with a
  // confirmation distance, it is taken once confirmed.
  Navigator first(map, robot::StereoRig({}),
                  {.prior_check = {.reacquire_distance_m = 0.5, .reacquire_max_m = 0.5}});
  first.Start(Pose3::Identity());
  EXPECT_TRUE(KeyframeOn(first, 1, 14, PlanarPose(1.2, 0, 0)).refused);
  EXPECT_TRUE(KeyframeOn(first, 2, 15, PlanarPose(1.5, 0, 0)).refused);
  update = KeyframeOn(first, 3, 16, PlanarPose(1.8, 0, 0));
  EXPECT_FALSE(update.refused);
  EXPECT_NEAR(update.state.distance_along_m, 1.8, 1e-6);
  // A turn bound of 0 is refused when the navigator is made.
  EXPECT_THROW(Navigator(map, robot::StereoRig({}),
                         {.prior_check = {.reacquire_max_m = 1.0, .reacquire_max_deg = 0.0}}),
               InputError);
}

TEST(Navigator, StaysGuidedByThePriorThroughFailuresForGuidedVoM) {
  const PoseGraph map = TenVertexMap();
  // Places that look alike: the scenes of taught vertices seen 0.3 m beyond the prior and turned
  // by 0.3 rad, consistently from one keyframe to the next.
  const Pose3 alias = PlanarPose(1.5, 0.0, 0.3);
  const Pose3 next_alias = alias * PlanarPose(0.3, 0.0, 0.0);

  // Unguided after the failure (the default): the alias matches, is refused, and the next one,
  // agreeing with it through VO, is taken as a reacquisition.
  Navigator plain(map, robot::StereoRig({}), {});
  LocalizedThenFailed(plain);
  const NavigatorUpdate refused = KeyframeOn(plain, 3, 14, alias);
  ASSERT_TRUE(refused.localization.has_value());
  EXPECT_TRUE(refused.localization->success);
  EXPECT_TRUE(refused.refused);
  const NavigatorUpdate reacquired = KeyframeOn(plain, 4, 15, next_alias);
  ASSERT_TRUE(reacquired.localization.has_value());
  EXPECT_TRUE(reacquired.localization->success);
  EXPECT_FALSE(reacquired.refused);
  EXPECT_TRUE(reacquired.reacquired);
  EXPECT_NEAR(YawOf(reacquired.state.T_map_vehicle), 0.3, 1e-6);

  // Guided for 1.4 m of VO: the taught landmarks, projected from the prior, are nowhere near the
  // aliases' keypoints, so they fail to match at 0.6 and 0.9 m on VO; the right scene localizes,
  // guided, at 1.2 m.
  Navigator guided(map, robot::StereoRig({}), {.prior_check = {.guided_vo_m = 1.4}});
  LocalizedThenFailed(guided);
  EXPECT_FALSE(KeyframeOn(guided, 3, 14, alias).localization->success);
  EXPECT_FALSE(KeyframeOn(guided, 4, 15, next_alias).localization->success);
  const NavigatorUpdate right = KeyframeOn(guided, 5, 16, PlanarPose(1.8, 0.05, 0.0));
  ASSERT_TRUE(right.localization.has_value());
  EXPECT_TRUE(right.localization->success);
  EXPECT_FALSE(right.refused);
  EXPECT_NEAR(right.state.lateral_error_m, 0.05, 1e-6);
  EXPECT_NEAR(YawOf(right.state.T_map_vehicle), 0.0, 1e-6);

  // From 1.4 m on VO the search is unguided again, so that a wrong prior can be reacquired.
  Navigator expired(map, robot::StereoRig({}), {.prior_check = {.guided_vo_m = 1.4}});
  LocalizedThenFailed(expired);
  for (int k = 3; k <= 5; ++k) {
    EXPECT_FALSE(KeyframeOn(expired, k, 99, Pose3::Identity()).localization->success);
  }
  const NavigatorUpdate unguided = KeyframeOn(expired, 6, 17, PlanarPose(2.4, 0.0, 0.3));
  ASSERT_TRUE(unguided.localization.has_value());  // 1.5 m on VO
  EXPECT_TRUE(unguided.localization->success);
  EXPECT_TRUE(unguided.refused);

  EXPECT_THROW(Navigator(map, robot::StereoRig({}), {.prior_check = {.guided_vo_m = -1.0}}),
               InputError);
}

/// Two feature sets of one keyframe as one.
StereoFeatures Joined(StereoFeatures a, const StereoFeatures& b) {
  a.features.keypoints.insert(a.features.keypoints.end(), b.features.keypoints.begin(),
                              b.features.keypoints.end());
  a.features.scores.insert(a.features.scores.end(), b.features.scores.begin(),
                           b.features.scores.end());
  cv::vconcat(a.features.descriptors, b.features.descriptors, a.features.descriptors);
  a.landmarks_vehicle.insert(a.landmarks_vehicle.end(), b.landmarks_vehicle.begin(),
                             b.landmarks_vehicle.end());
  return a;
}

/// Vertex `vertex`'s scene seen from `T_scene_live`, each descriptor also on a keypoint of a
/// landmark that is nowhere (scene `stray_seed`'s) and nearer to it (the right ones are moved by
/// 0.5): unguided, every taught landmark matches its stray and the pose fails; guided from a
/// prior near the truth, the right keypoints are the ones near the landmarks' projections.
StereoFeatures WithStrays(int vertex, std::uint64_t stray_seed, const Pose3& T_scene_live) {
  StereoFeatures right = SceneFeatures(200, 10 + vertex, T_scene_live);
  right.features.descriptors += cv::Scalar(0.5);
  StereoFeatures strays = SceneFeatures(200, stray_seed, T_scene_live);
  SceneFeatures(200, 10 + vertex, Pose3::Identity())
      .features.descriptors.copyTo(strays.features.descriptors);
  return Joined(strays, right);
}

TEST(Navigator, RetriesGuidedWhereAnUnguidedMatchIsRefusedForGuidedRetryVoM) {
  const PoseGraph map = TenVertexMap();
  // At 1.2 m, where VO puts it, the vehicle sees vertex 4's scene from 5 cm left of it, and a
  // twin of that scene (a repeated structure) seen as from 0.3 m further on, turned by 0.3 rad,
  // whose descriptors are the nearer ones: unguided, every taught landmark matches its twin.
  StereoFeatures right = SceneFeatures(200, 14, PlanarPose(1.2, 0.05, 0.0));
  right.features.descriptors += cv::Scalar(0.5);
  const StereoFeatures twins = Joined(SceneFeatures(200, 14, PlanarPose(1.5, 0.0, 0.3)), right);

  // Unguided after the failure (the default): the twin localizes and is refused.
  Navigator plain(map, robot::StereoRig({}), {});
  LocalizedThenFailed(plain);
  NavigatorUpdate update = KeyframeWith(plain, 3, twins);
  ASSERT_TRUE(update.localization.has_value());
  EXPECT_TRUE(update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.guided);
  EXPECT_FALSE(update.retry);

  // With a guided retry up to 1.4 m of VO: matched again from the prior, where only the right
  // scene's keypoints are, the answer agrees with the prior and is taken.
  Navigator retry(map, robot::StereoRig({}), {.prior_check = {.guided_retry_vo_m = 1.4}});
  LocalizedThenFailed(retry);
  update = KeyframeWith(retry, 3, twins);
  ASSERT_TRUE(update.localization.has_value());
  EXPECT_TRUE(update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.guided);
  EXPECT_TRUE(update.retry);
  EXPECT_FALSE(update.reacquired);
  EXPECT_TRUE(update.state.localized);
  EXPECT_EQ(update.state.refused, 0);
  EXPECT_EQ(update.state.failures, 1);
  EXPECT_EQ(update.state.guided_retries, 1);
  EXPECT_EQ(update.state.guided_retries_taken, 1);
  // Within millimetres: a few twins fall inside the guided radius too (the twin is 0.3 m and
  // 0.3 rad off).
  EXPECT_NEAR(update.state.lateral_error_m, 0.05, 0.005);
  EXPECT_NEAR(YawOf(update.state.T_map_vehicle), 0.0, 1e-3);

  // An unguided answer that agrees with the prior is taken as it is, with no retry: after the
  // failure, the right scene alone.
  Navigator agreeing(map, robot::StereoRig({}), {.prior_check = {.guided_retry_vo_m = 1.4}});
  LocalizedThenFailed(agreeing);
  update = KeyframeWith(agreeing, 3, SceneFeatures(200, 14, PlanarPose(1.2, 0.05, 0.0)));
  EXPECT_TRUE(update.state.localized);
  EXPECT_FALSE(update.guided);
  EXPECT_FALSE(update.retry);
  EXPECT_EQ(update.state.guided_retries, 0);

  // An unguided match that finds nothing (WithStrays); guided from the prior, the right scene.
  const StereoFeatures lost_features = WithStrays(4, 77, PlanarPose(1.2, 0.05, 0.0));
  Navigator lost(map, robot::StereoRig({}), {.prior_check = {.guided_retry_vo_m = 1.4}});
  LocalizedThenFailed(lost);
  Navigator lost_plain(map, robot::StereoRig({}), {});
  LocalizedThenFailed(lost_plain);
  EXPECT_FALSE(KeyframeWith(lost_plain, 3, lost_features).localization->success);
  update = KeyframeWith(lost, 3, lost_features);
  EXPECT_TRUE(update.localization->success);
  EXPECT_TRUE(update.guided);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.lateral_error_m, 0.05, 0.005);

  // A retry that finds nothing either leaves the refusal as it was, and the twin that follows,
  // agreeing with it through VO, is still taken as a reacquisition.
  const StereoFeatures twin = SceneFeatures(200, 14, PlanarPose(1.5, 0.0, 0.3));
  Navigator failed_retry(map, robot::StereoRig({}), {.prior_check = {.guided_retry_vo_m = 1.4}});
  LocalizedThenFailed(failed_retry);
  update = KeyframeWith(failed_retry, 3, twin);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.guided);
  EXPECT_FALSE(update.retry);
  EXPECT_FALSE(update.reacquired);
  EXPECT_EQ(update.state.guided_retries, 1);
  EXPECT_EQ(update.state.guided_retries_taken, 0);
  update =
      KeyframeWith(failed_retry, 4,
                   SceneFeatures(200, 15, PlanarPose(1.5, 0.0, 0.3) * PlanarPose(0.3, 0.0, 0.0)));
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.reacquired);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(YawOf(update.state.T_map_vehicle), 0.3, 1e-6);

  // Beyond the retry distance (0.6 m on VO here, the retry up to 0.5 m), the refusal stands.
  Navigator expired(map, robot::StereoRig({}), {.prior_check = {.guided_retry_vo_m = 0.5}});
  LocalizedThenFailed(expired);
  update = KeyframeWith(expired, 3, twins);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.guided);
  EXPECT_FALSE(update.state.localized);

  EXPECT_THROW(Navigator(map, robot::StereoRig({}), {.prior_check = {.guided_retry_vo_m = -1.0}}),
               InputError);
}

TEST(Navigator, RefusedGuidedRetriesConfirmEachOtherForGuidedRetryReacquires) {
  const PoseGraph map = TenVertexMap();
  // VO has drifted: the vehicle is 0.4 m left of the prior, beyond the 0.3 m (+ 5% of VO) bound.
  // Unguided the pose fails on the strays (WithStrays); guided from the prior it is found.
  auto drifted = [](int vertex) {
    return WithStrays(vertex, 70 + vertex, PlanarPose(0.3 * vertex, 0.4, 0.0));
  };
  const PriorCheckConfig retry{.guided_retry_vo_m = 5.0};

  // Without it the retries are refused and the unguided failures stand: nothing waits.
  Navigator plain(map, robot::StereoRig({}), {.prior_check = retry});
  LocalizedThenFailed(plain);
  for (int k = 3; k <= 4; ++k) {
    const NavigatorUpdate update = KeyframeWith(plain, k, drifted(k + 1));
    EXPECT_FALSE(update.localization->success);
    EXPECT_FALSE(update.retry);
    EXPECT_FALSE(update.state.localized);
  }
  EXPECT_EQ(plain.state().guided_retries, 2);
  EXPECT_EQ(plain.state().guided_retries_taken, 0);

  // With it the first refused retry waits, and the second, agreeing with it through VO, is taken
  // as a reacquisition: the estimate moves the 0.4 m.
  PriorCheckConfig reacquiring = retry;
  reacquiring.guided_retry_reacquires = true;
  Navigator navigator(map, robot::StereoRig({}), {.prior_check = reacquiring});
  LocalizedThenFailed(navigator);
  NavigatorUpdate update = KeyframeWith(navigator, 3, drifted(4));
  ASSERT_TRUE(update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_TRUE(update.retry);
  EXPECT_TRUE(update.guided);
  EXPECT_FALSE(update.reacquired);
  update = KeyframeWith(navigator, 4, drifted(5));
  ASSERT_TRUE(update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.retry);
  EXPECT_TRUE(update.reacquired);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.lateral_error_m, 0.4, 0.01);
  EXPECT_NEAR(update.state.distance_along_m, 1.5, 0.01);
  EXPECT_EQ(update.state.guided_retries, 2);
  EXPECT_EQ(update.state.guided_retries_taken, 1);
  EXPECT_EQ(update.state.refused, 1);

  // Where the unguided match finds an answer, refused (a twin of the scene 0.3 m on and turned by
  // 0.3 rad, whose descriptors are the nearer), that answer waits as before, though the retry
  // found the right scene, refused too.
  StereoFeatures right = SceneFeatures(200, 14, PlanarPose(1.2, 0.4, 0.0));
  right.features.descriptors += cv::Scalar(0.5);
  Navigator twinned(map, robot::StereoRig({}), {.prior_check = reacquiring});
  LocalizedThenFailed(twinned);
  update =
      KeyframeWith(twinned, 3, Joined(SceneFeatures(200, 14, PlanarPose(1.5, 0.0, 0.3)), right));
  ASSERT_TRUE(update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.retry);
  EXPECT_FALSE(update.guided);
  EXPECT_EQ(update.state.guided_retries, 1);
  EXPECT_NEAR(YawOf(update.localization->T_vertex_live), 0.3, 1e-3);
}

TEST(Navigator, GuidedRetriesTakenNeedNotNarrowTheReacquisitionBound) {
  const PoseGraph map = TenVertexMap();
  // Localized at 0.6 m, a failure, then at 1.2 m a localization where the prior is (matched
  // guided, `retried`, or unguided); then VO is 0.5 m short: two answers at 2.0 m and 2.3 m agree
  // with each other, beyond the check (0.1 m + 50% of the distance on VO) and, 0.6 m on VO since
  // 1.2 m, beyond the reacquisition bound (0.1 m + 50% of 0.6 m). What becomes of the second is
  // returned.
  auto drive = [&](bool ignore_retries, bool retried) {
    Navigator navigator(map, robot::StereoRig({}),
                        {.prior_check = {.max_correction_m = 0.1,
                                         .correction_per_vo_m = 0.5,
                                         .reacquire_max_m = 0.1,
                                         .reacquire_max_ignores_retries = ignore_retries,
                                         .guided_retry_vo_m = 5.0}});
    LocalizedThenFailed(navigator);
    const NavigatorUpdate at_prior =
        KeyframeWith(navigator, 3,
                     retried ? WithStrays(4, 74, PlanarPose(1.2, 0, 0))
                             : SceneFeatures(200, 14, PlanarPose(1.2, 0, 0)));
    EXPECT_TRUE(at_prior.state.localized);
    EXPECT_EQ(at_prior.retry, retried);
    EXPECT_TRUE(KeyframeOn(navigator, 4, 17, PlanarPose(2.0, 0, 0)).refused);
    return KeyframeOn(navigator, 5, 18, PlanarPose(2.3, 0, 0));
  };
  // By default the retry taken at 1.2 m starts d again: refused.
  NavigatorUpdate update = drive(false, true);
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_TRUE(update.refused);
  EXPECT_NEAR(update.state.distance_along_m, 1.8, 0.005);  // a retry's answer: within millimetres
  // Ignoring retries, d runs from 0.6 m: within 0.1 m + 50% of 1.2 m, a reacquisition.
  update = drive(true, true);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.reacquired);
  EXPECT_NEAR(update.state.distance_along_m, 2.3, 1e-6);
  // An unguided localization taken at 1.2 m starts it again all the same.
  update = drive(true, false);
  EXPECT_TRUE(update.refused);
  EXPECT_FALSE(update.reacquired);
}

TEST(Navigator, AWindowOfCorrectionsStopsLocalizationsThatHoldTheEstimateBack) {
  const PoseGraph map = TenVertexMap();
  // Localized at 0.6 m; then VO drives 0.3 m a keyframe while every localization puts the
  // vehicle 0.1 m behind the prior (at 0.8, 1.0, 1.2 m): each correction alone is within 0.15 m.
  auto drive = [&](double window_m) {
    Navigator navigator(
        map, robot::StereoRig({}),
        {.prior_check = {.max_correction_m = 0.15, .correction_window_m = window_m}});
    navigator.Start(PlanarPose(0.3, 0, 0));
    std::vector<NavigatorUpdate> updates;
    updates.push_back(KeyframeOn(navigator, 1, 12, PlanarPose(0.6, 0, 0)));
    for (int k = 2; k <= 4; ++k) {
      updates.push_back(KeyframeOn(navigator, k, 11 + k, PlanarPose(0.4 + 0.2 * k, 0, 0)));
    }
    return updates;
  };
  // Without a window all are taken, and the estimate falls behind VO by 0.3 m.
  std::vector<NavigatorUpdate> plain = drive(0.0);
  for (const NavigatorUpdate& update : plain) EXPECT_FALSE(update.refused);
  EXPECT_NEAR(plain.back().state.distance_along_m, 1.2, 0.005);
  // With a 2 m window the first is taken; with the second the sum, 0.2 m, passes 0.15 m + 2 x
  // 0.05 x 0.3 m, and the estimate goes on with VO from 0.8 m.
  std::vector<NavigatorUpdate> windowed = drive(2.0);
  EXPECT_FALSE(windowed[1].refused);
  EXPECT_TRUE(windowed[2].refused);
  EXPECT_NEAR(windowed[2].state.distance_along_m, 1.1, 0.005);
  // With a window of 0.25 m of VO each correction is out of it at the next keyframe, 0.3 m on:
  // all taken.
  std::vector<NavigatorUpdate> short_window = drive(0.25);
  EXPECT_FALSE(short_window[2].refused);
  EXPECT_FALSE(short_window[3].refused);

  // Corrections that undo each other (0.1 m behind, then on the prior's place again after VO's
  // next 0.3 m) sum to little: all taken with the window.
  Navigator jitter(map, robot::StereoRig({}),
                   {.prior_check = {.max_correction_m = 0.15, .correction_window_m = 2.0}});
  jitter.Start(PlanarPose(0.3, 0, 0));
  EXPECT_TRUE(KeyframeOn(jitter, 1, 12, PlanarPose(0.6, 0, 0)).state.localized);
  for (int k = 2; k <= 6; ++k) {
    const double at = 0.3 * (k + 1) - (k % 2 == 0 ? 0.1 : 0.0);
    const NavigatorUpdate update =
        KeyframeOn(jitter, k, 10 + static_cast<int>(std::lround(at / 0.3)), PlanarPose(at, 0, 0));
    EXPECT_FALSE(update.refused) << k;
    EXPECT_NEAR(update.state.distance_along_m, at, 0.01) << k;
  }

  EXPECT_THROW(Navigator(map, robot::StereoRig({}), {.prior_check = {.correction_window_m = -1.0}}),
               InputError);
}

TEST(Navigator, APlanarCheckIgnoresTheDriftOfRollPitchAndHeight) {
  const PoseGraph map = TenVertexMap();
  // Localized at 0.6 m, then a keyframe of an unknown scene; VO then reports the next 0.3 m
  // pitched up by 8 deg (its drift), and the features put the vehicle, level, where it truly
  // is: the full check sees an 8 deg turn.
  auto drive = [&](bool planar) {
    Navigator navigator(map, robot::StereoRig({}), {.prior_check = {.planar = planar}});
    navigator.Start(PlanarPose(0.3, 0, 0));
    EXPECT_TRUE(KeyframeOn(navigator, 1, 12, PlanarPose(0.6, 0, 0)).state.localized);
    EXPECT_FALSE(KeyframeOn(navigator, 2, 99, Pose3::Identity()).state.localized);
    Pose3 pitched = PlanarPose(0.3, 0, 0);
    pitched.rotate(Eigen::AngleAxisd(-8.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()));
    VoUpdate vo;
    vo.T_previous_live = pitched;
    vo.keyframe = KeyframeEvent{.index = 3,
                                .T_previous_keyframe = pitched,
                                .features = SceneFeatures(200, 14, PlanarPose(1.2, 0, 0))};
    return navigator.Update(vo);
  };
  NavigatorUpdate update = drive(false);
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_TRUE(update.refused);
  update = drive(true);
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.state.localized);
  // The estimate is level again.
  const Eigen::Vector3d up = update.state.T_map_vehicle.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(up.z(), std::cos(0.5 * std::numbers::pi / 180.0));
  EXPECT_NEAR(update.state.T_map_vehicle.translation().x(), 1.2, 1e-6);
}

TEST(Navigator, AllowsMoreTurnTheLongerItDroveOnVo) {
  const PoseGraph map = TenVertexMap();
  // Localized at vertex 1, then six keyframes of an unknown scene (1.8 m on VO, which says
  // straight on), then at 2.1 m on VO vertex 8's scene, seen turned by 7 deg: VO's heading had
  // drifted.
  auto drive = [&](const PriorCheckConfig& check) {
    Navigator navigator(map, robot::StereoRig({}), {.prior_check = check});
    navigator.Start(PlanarPose(0.3, 0, 0));
    EXPECT_TRUE(KeyframeOn(navigator, 1, 11, PlanarPose(0.3, 0, 0)).state.localized);
    for (int k = 2; k <= 7; ++k) {
      EXPECT_FALSE(KeyframeOn(navigator, k, 90 + k, Pose3::Identity()).state.localized);
    }
    EXPECT_NEAR(navigator.state().vo_distance_since_localization_m, 1.8, 1e-9);
    return KeyframeOn(navigator, 8, 18, PlanarPose(2.4, 0.0, 7.0 * std::numbers::pi / 180.0));
  };
  // 5 deg + 0 deg/m: refused. 5 deg + 1.5 deg/m x 2.1 m = 8.15 deg: taken, the heading corrected.
  NavigatorUpdate update = drive({});
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_TRUE(update.refused);
  update = drive({.correction_per_vo_deg = 1.5});
  ASSERT_TRUE(update.localization && update.localization->success);
  EXPECT_FALSE(update.refused);
  EXPECT_TRUE(update.state.localized);
  EXPECT_NEAR(update.state.heading_error_rad, 7.0 * std::numbers::pi / 180.0, 1e-3);
  // 0.5 deg/m allows 6.05 deg: refused.
  EXPECT_TRUE(drive({.correction_per_vo_deg = 0.5}).refused);
  // A negative rate is refused when the navigator is made.
  EXPECT_THROW(Navigator(map, robot::StereoRig({}), {.prior_check = {.correction_per_vo_deg = -1}}),
               InputError);
}

TEST(Navigator, AHeadingGainTakesAShareOfALocalizationsTurnAndAllOfItsPosition) {
  const PoseGraph map = TenVertexMap();
  constexpr double kDeg = std::numbers::pi / 180.0;
  // The first localization sees the vehicle turned by 3 deg at 0.3 m; the next, 0.3 m on by VO
  // along that heading, sees it 0.1 m to the left of the taught path and turned by -1 deg.
  auto drive = [&](double gain) {
    Navigator navigator(map, robot::StereoRig({}), {.prior_check = {.heading_gain = gain}});
    navigator.Start(PlanarPose(0.3, 0, 0));
    std::vector<NavigatorUpdate> updates;
    updates.push_back(KeyframeOn(navigator, 1, 11, PlanarPose(0.3, 0.0, 3.0 * kDeg)));
    updates.push_back(KeyframeOn(navigator, 2, 12, PlanarPose(0.6, 0.1, -1.0 * kDeg)));
    return updates;
  };
  // Gain 1: each localization's heading.
  std::vector<NavigatorUpdate> whole = drive(1.0);
  ASSERT_TRUE(whole[1].state.localized);
  EXPECT_NEAR(whole[0].state.heading_error_rad, 3.0 * kDeg, 1e-3);
  EXPECT_NEAR(whole[1].state.heading_error_rad, -1.0 * kDeg, 1e-3);
  // Gain 0.25: the first localization is taken whole (there is no prior yet); of the second's
  // turn from the prior's 3 deg to -1 deg a quarter is taken, 3 - 1 = 2 deg, and all of its
  // position.
  std::vector<NavigatorUpdate> blended = drive(0.25);
  ASSERT_TRUE(blended[1].state.localized);
  EXPECT_FALSE(blended[1].refused);
  EXPECT_NEAR(blended[0].state.heading_error_rad, 3.0 * kDeg, 1e-3);
  EXPECT_NEAR(blended[1].state.heading_error_rad, 2.0 * kDeg, 1e-3);
  EXPECT_NEAR(blended[1].state.T_map_vehicle.translation().x(), 0.6, 1e-3);
  EXPECT_NEAR(blended[1].state.lateral_error_m, 0.1, 1e-3);
  // The vehicle stays level.
  const Eigen::Vector3d up = blended[1].state.T_map_vehicle.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(up.z(), 1.0, 1e-9);

  // A reacquisition is taken whole: localized at 0.3 m, then two localizations 1 m ahead of VO
  // and turned by 8 deg, both refused, the second confirming the first.
  Navigator reacquiring(map, robot::StereoRig({}), {.prior_check = {.heading_gain = 0.25}});
  reacquiring.Start(PlanarPose(0.3, 0, 0));
  ASSERT_TRUE(KeyframeOn(reacquiring, 1, 11, PlanarPose(0.3, 0, 0)).state.localized);
  EXPECT_TRUE(KeyframeOn(reacquiring, 2, 15, PlanarPose(1.6, 0.0, 8.0 * kDeg)).refused);
  const NavigatorUpdate reacquired =
      KeyframeOn(reacquiring, 3, 16, PlanarPose(1.9, 0.0, 8.0 * kDeg));
  ASSERT_TRUE(reacquired.reacquired);
  EXPECT_NEAR(reacquired.state.heading_error_rad, 8.0 * kDeg, 1e-3);
  EXPECT_NEAR(reacquired.state.T_map_vehicle.translation().x(), 1.9, 1e-3);

  EXPECT_THROW(Navigator(map, robot::StereoRig({}), {.prior_check = {.heading_gain = 0.0}}),
               InputError);
  EXPECT_THROW(Navigator(map, robot::StereoRig({}), {.prior_check = {.heading_gain = 1.5}}),
               InputError);
}

/// Signed lateral distance (left positive) of `position` from the polyline `path` (x, y).
double LateralOf(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& position) {
  double best = std::numeric_limits<double>::infinity();
  double lateral = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d segment = path[i + 1] - path[i];
    const double t =
        std::clamp((position - path[i]).dot(segment) / segment.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d offset = position - (path[i] + t * segment);
    if (offset.norm() < best) {
      best = offset.norm();
      const Eigen::Vector2d tangent = segment.normalized();
      lateral = tangent.x() * offset.y() - tangent.y() * offset.x();
    }
  }
  return lateral;
}

TEST(Navigator, LocalizesARepeatDrivenHalfAMetreBesideTheTeach) {
  NoonWorld noon(sim::testing::TestDir());
  const FrontEnd front_end(noon.world.rig(), {.kind = "orb", .max_features = 1000});

  // Teach: drive the route's first 9 m at noon; each VO keyframe becomes a taught vertex.
  PoseGraph map;
  std::vector<Eigen::Vector2d> taught_path_world;
  {
    VisualOdometry vo({});
    DriveAlongRoute(noon, {.from_m = 0.0, .to_m = 9.0, .frame_period_ns = 300'000'000},
                    [&](const robot::StereoFrame& frame, const Pose3& T_world_vehicle) {
                      const VoUpdate update = vo.Track(frame.t_ns, front_end.Process(frame));
                      if (!update.keyframe) return;
                      map.AddKeyframe(PoseGraph::kTeachRun, frame.t_ns, update.keyframe->features,
                                      update.keyframe->T_previous_keyframe);
                      taught_path_world.push_back(T_world_vehicle.translation().head<2>());
                    });
  }
  ASSERT_GT(map.RunSize(PoseGraph::kTeachRun), 20u);

  // Repeat 0.5 m to the left, starting where the teach started as far as the estimate knows.
  VisualOdometry vo({});
  Navigator navigator(map, noon.world.rig(), {});
  navigator.Start(Pose3::Identity());
  int localized = 0;
  double worst_lateral_m = 0.0;
  double worst_heading_rad = 0.0;
  DriveAlongRoute(
      noon, {.from_m = 0.5, .to_m = 8.0, .offset_m = 0.5, .frame_period_ns = 300'000'000},
      [&](const robot::StereoFrame& frame, const Pose3& T_world_vehicle) {
        const NavigatorUpdate update =
            navigator.Update(vo.Track(frame.t_ns, front_end.Process(frame)));
        if (!update.localization || !update.localization->success) return;
        ++localized;
        // Ground truth: lateral offset from the driven teach path; heading along the route.
        const double true_lateral =
            LateralOf(taught_path_world, T_world_vehicle.translation().head<2>());
        const double true_heading = std::remainder(
            YawOf(T_world_vehicle) - noon.world.route().HeadingAt(0.0), 2.0 * std::numbers::pi);
        worst_lateral_m =
            std::max(worst_lateral_m, std::abs(update.state.lateral_error_m - true_lateral));
        worst_heading_rad =
            std::max(worst_heading_rad, std::abs(update.state.heading_error_rad - true_heading));
        std::printf(
            "loc: along %.2f m, lateral %.3f m (true %.3f), heading %.2f deg (true %.2f), "
            "inliers %d at vertex %u\n",
            update.state.distance_along_m, update.state.lateral_error_m, true_lateral,
            update.state.heading_error_rad * 180 / std::numbers::pi,
            true_heading * 180 / std::numbers::pi, update.localization->inliers,
            update.localization->vertex.index);
      });

  // Every attempt localized, each within 5 cm of the true lateral offset.
  const PathState& state = navigator.state();
  std::printf("attempts %d, failures %d, worst lateral error %.3f m, worst heading %.2f deg\n",
              state.attempts, state.failures, worst_lateral_m,
              worst_heading_rad * 180 / std::numbers::pi);
  EXPECT_GT(state.attempts, 15);
  EXPECT_EQ(state.failures, 0);
  EXPECT_EQ(localized, state.attempts);
  EXPECT_TRUE(state.localized);
  EXPECT_LT(state.vo_distance_since_localization_m, 0.5);
  EXPECT_LT(worst_lateral_m, 0.05);
  EXPECT_LT(worst_heading_rad, 1.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(state.lateral_error_m, 0.5, 0.1);
}

}  // namespace
}  // namespace vtrb::localization
