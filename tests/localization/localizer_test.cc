#include "localization/navigator/localizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "localization/vo/visual_odometry.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// A point seen by the camera: where it is (in the world, or in the vehicle frame for a point that
/// moves with the vehicle) and its descriptor.
struct Point {
  Eigen::Vector3d position;
  std::vector<float> descriptor;
};

std::vector<Point> RandomPoints(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ahead(3.0, 15.0), side(-4.0, 4.0), up(0.0, 2.0);
  std::uniform_real_distribution<float> value(0.0f, 100.0f);
  std::vector<Point> points(count);
  for (Point& point : points) {
    point.position = {ahead(rng), side(rng), up(rng)};
    point.descriptor.resize(16);
    for (float& v : point.descriptor) v = value(rng);
  }
  return points;
}

/// Features seen from T_world_vehicle: the world points, and points fixed in the vehicle frame
/// (what a descriptor that encodes its pixel position sees: the same match at the same pixel from
/// anywhere on a flat road).
StereoFeatures Seen(const std::vector<Point>& world, const std::vector<Point>& vehicle_fixed,
                    const Pose3& T_world_vehicle) {
  const robot::StereoRig rig({});
  StereoFeatures features;
  features.features.kind = "sift";
  std::vector<const std::vector<float>*> descriptors;
  auto add = [&](const Eigen::Vector3d& point_vehicle, const std::vector<float>& descriptor) {
    features.landmarks_vehicle.push_back(point_vehicle);
    const auto pixel = rig.ProjectVehicle(point_vehicle);
    features.features.keypoints.emplace_back(pixel ? pixel->u : -1.0, pixel ? pixel->v : -1.0);
    features.features.scores.push_back(1.0f);
    descriptors.push_back(&descriptor);
  };
  for (const Point& point : world)
    add(T_world_vehicle.inverse() * point.position, point.descriptor);
  for (const Point& point : vehicle_fixed) add(point.position, point.descriptor);
  features.features.descriptors.create(static_cast<int>(descriptors.size()), 16, CV_32F);
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    std::copy(descriptors[i]->begin(), descriptors[i]->end(),
              features.features.descriptors.ptr<float>(static_cast<int>(i)));
  }
  return features;
}

/// Seven taught vertices 0.5 m apart along +x. All see the same 60 world points and 30 points
/// fixed in the vehicle frame; vertex 5 sees 80 vehicle-fixed points instead (as many as there
/// are).
PoseGraph Map(const std::vector<Point>& world, const std::vector<Point>& vehicle_fixed) {
  PoseGraph map;
  for (int i = 0; i < 7; ++i) {
    const std::size_t seen = std::min<std::size_t>(vehicle_fixed.size(), i == 5 ? 80 : 30);
    const std::vector<Point> fixed(vehicle_fixed.begin(), vehicle_fixed.begin() + seen);
    map.AddKeyframe(PoseGraph::kTeachRun, i, Seen(world, fixed, PlanarPose(0.5 * i, 0.0, 0.0)),
                    i == 0 ? Pose3::Identity() : PlanarPose(0.5, 0.0, 0.0));
  }
  return map;
}

double PlanarError(const Pose3& a, const Pose3& b) {
  return (a.translation() - b.translation()).head<2>().norm();
}

TEST(Localizer, PoolsTheWindowSoThatSamePixelMatchesAtOneVertexDoNotWin) {
  const std::vector<Point> world = RandomPoints(60, 1);
  const std::vector<Point> vehicle_fixed = RandomPoints(80, 2);
  const PoseGraph map = Map(world, vehicle_fixed);
  // Live: 0.2 m past vertex 2 and 0.1 m to its left, seeing the world and all 80 fixed points.
  const Pose3 T_map_live = PlanarPose(1.2, 0.1, 0.02);
  const StereoFeatures live = Seen(world, vehicle_fixed, T_map_live);
  const robot::StereoRig rig({});

  // Each vertex on its own: vertex 5's 80 "no motion" matches beat the 60 world matches, and the
  // pose is vertex 5's own, 1.3 m off.
  Localizer::Config per_vertex;
  per_vertex.joint_window = false;
  const LocalizationResult alone =
      Localizer(map, rig, per_vertex)
          .Localize(live, PlanarPose(1.5, 0.0, 0.0), std::nullopt, false);
  ASSERT_TRUE(alone.success);
  EXPECT_EQ(alone.vertex.index, 5u);
  EXPECT_EQ(alone.inliers, 80);
  EXPECT_LT(alone.T_vertex_live.translation().norm(), 1e-6);
  EXPECT_EQ(alone.candidates, 7);

  // Pooled: the world points agree from all seven vertices, the fixed points of each vertex only
  // with "no motion from that vertex". The true pose wins, reported from the nearest vertex.
  const Localizer localizer(map, rig, {});
  const LocalizationResult pooled =
      localizer.Localize(live, PlanarPose(1.5, 0.0, 0.0), std::nullopt, false);
  ASSERT_TRUE(pooled.success);
  EXPECT_EQ(pooled.vertex.index, 2u);
  const Pose3 estimate = localizer.T_map_vertices()[pooled.vertex.index] * pooled.T_vertex_live;
  EXPECT_LT(PlanarError(estimate, T_map_live), 1e-3);
  EXPECT_NEAR(std::atan2(estimate.linear()(1, 0), estimate.linear()(0, 0)), 0.02, 1e-4);
  // Each live keypoint counts once, though its world point matched at all seven vertices.
  EXPECT_EQ(pooled.inliers, 60);
  EXPECT_EQ(pooled.candidates, 7);
  EXPECT_GE(pooled.matches, 7 * 60);
}

TEST(Localizer, GuidedMatchingFindsThePoseFromAPriorOffByHalfAMetre) {
  const std::vector<Point> world = RandomPoints(60, 3);
  const PoseGraph map = Map(world, {});
  const Pose3 T_map_live = PlanarPose(2.1, -0.2, -0.03);
  const StereoFeatures live = Seen(world, {}, T_map_live);
  const Localizer localizer(map, robot::StereoRig({}), {});
  const LocalizationResult result =
      localizer.Localize(live, PlanarPose(2.6, 0.0, 0.0), std::nullopt, true);
  ASSERT_TRUE(result.success);
  EXPECT_EQ(result.vertex.index, 4u);
  EXPECT_EQ(result.candidates, 5);  // vertices 2 to 6 around vertex 5, nearest the prior
  EXPECT_GE(result.inliers, 30);    // near points project beyond the guided radius (44 here)
  EXPECT_LE(result.inliers, 60);
  const Pose3 estimate = localizer.T_map_vertices()[result.vertex.index] * result.T_vertex_live;
  EXPECT_LT(PlanarError(estimate, T_map_live), 1e-3);
}

TEST(Localizer, RematchGuidedByTheFirstEstimateRecoversRepeatedTexture) {
  // 40 distinct points, and 20 pairs of twins: two places with the same descriptor, which the
  // ratio test refuses when every live keypoint competes with every taught one.
  std::vector<Point> world = RandomPoints(80, 6);
  for (int i = 40; i < 80; i += 2) world[i + 1].descriptor = world[i].descriptor;
  const PoseGraph map = Map(world, {});
  const Pose3 T_map_live = PlanarPose(1.2, 0.1, 0.02);
  const StereoFeatures live = Seen(world, {}, T_map_live);
  const robot::StereoRig rig({});
  const Pose3 prior = PlanarPose(1.5, 0.0, 0.0);

  const LocalizationResult once =
      Localizer(map, rig, {}).Localize(live, prior, std::nullopt, false);
  ASSERT_TRUE(once.success);
  EXPECT_EQ(once.inliers, 40);  // the distinct points only

  Localizer::Config config;
  config.rematch_radius_px = 20.0;
  const Localizer localizer(map, rig, config);
  const LocalizationResult twice = localizer.Localize(live, prior, std::nullopt, false);
  ASSERT_TRUE(twice.success);
  // Near where the first estimate puts it, a twin has one candidate, unless the other lands
  // within the radius too (one pair here).
  EXPECT_EQ(twice.inliers, 78);
  EXPECT_EQ(twice.candidates, 13);  // 0 to 6 around vertex 3, then 0 to 5 around vertex 2
  const Pose3 estimate = localizer.T_map_vertices()[twice.vertex.index] * twice.T_vertex_live;
  EXPECT_LT(PlanarError(estimate, T_map_live), 1e-3);

  config.rematch_radius_px = -1.0;
  EXPECT_THROW(Localizer(map, rig, config), InputError);
}

TEST(Localizer, FailsOnAnUnknownSceneAndKeepsThePrior) {
  const PoseGraph map = Map(RandomPoints(60, 4), {});
  const StereoFeatures live = Seen(RandomPoints(60, 5), {}, Pose3::Identity());
  const Localizer localizer(map, robot::StereoRig({}), {});
  const Pose3 prior = PlanarPose(1.6, 0.1, 0.0);
  const LocalizationResult result = localizer.Localize(live, prior, std::nullopt, false);
  EXPECT_FALSE(result.success);
  EXPECT_LT(result.inliers, 6);
  const Pose3 kept = localizer.T_map_vertices()[result.vertex.index] * result.T_vertex_live;
  EXPECT_LT(PlanarError(kept, prior), 1e-9);
}

}  // namespace
}  // namespace vtrb::localization
