#include "localization/pose/point_alignment.h"

#include <gtest/gtest.h>

#include <random>

#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// A pose with a rotation about a tilted axis and a translation (metres).
Pose3 SomePose() {
  Pose3 T = Pose3::Identity();
  T.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.5, -0.4, 0.25);
  return T;
}

std::vector<Eigen::Vector3d> RandomPoints(int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    points.emplace_back(coordinate(rng), coordinate(rng), 0.2 * coordinate(rng));
  }
  return points;
}

TEST(AlignPoints, IsExactOnNoiseFreePointsWithAProperRotation) {
  std::mt19937_64 rng(3);
  const Pose3 T_target_source = SomePose();
  const std::vector<Eigen::Vector3d> source = RandomPoints(20, rng);
  std::vector<Eigen::Vector3d> target;
  std::vector<double> weights;
  for (std::size_t i = 0; i < source.size(); ++i) {
    target.push_back(T_target_source * source[i]);
    weights.push_back(0.1 + static_cast<double>(i));
  }
  for (const auto& w : {std::vector<double>{}, weights}) {
    const std::optional<Pose3> estimate = AlignPoints(source, target, w);
    ASSERT_TRUE(estimate);
    EXPECT_TRUE(estimate->matrix().isApprox(T_target_source.matrix(), 1e-9))
        << "estimate\n"
        << estimate->matrix() << "\ntruth\n"
        << T_target_source.matrix();
    EXPECT_NEAR(estimate->linear().determinant(), 1.0, 1e-12);
  }
}

TEST(AlignPoints, ReturnsAProperRotationForMirroredPoints) {
  // A reflection fits the mirrored points best; the determinant fix must give a rotation instead.
  std::mt19937_64 rng(5);
  const std::vector<Eigen::Vector3d> source = RandomPoints(10, rng);
  std::vector<Eigen::Vector3d> target;
  for (const Eigen::Vector3d& p : source) target.emplace_back(p.x(), p.y(), -p.z());
  const std::optional<Pose3> estimate = AlignPoints(source, target);
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((estimate->linear().transpose() * estimate->linear())
                  .isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(AlignPoints, RejectsTooFewAndDegeneratePoints) {
  EXPECT_FALSE(AlignPoints({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}));
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_FALSE(AlignPoints(line, line));
}

TEST(AlignPoints, WeightsPullTheFitTowardsHeavyPairs) {
  // Four exact pairs and one displaced pair: with a tiny weight on it, the fit stays exact.
  std::mt19937_64 rng(9);
  const Pose3 T = SomePose();
  std::vector<Eigen::Vector3d> source = RandomPoints(5, rng);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(T * p);
  target[4] += Eigen::Vector3d(3, 0, 0);
  const auto weighted = AlignPoints(source, target, {1, 1, 1, 1, 1e-9});
  const auto unweighted = AlignPoints(source, target);
  ASSERT_TRUE(weighted && unweighted);
  EXPECT_LT((weighted->translation() - T.translation()).norm(), 1e-6);
  EXPECT_GT((unweighted->translation() - T.translation()).norm(), 0.1);
}

TEST(RansacPoseEstimator, RecoversThePoseWithHalfOutliers) {
  std::mt19937_64 rng(21);
  const Pose3 T_target_source = SomePose();
  const std::vector<Eigen::Vector3d> source = RandomPoints(200, rng);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> far(-10.0, 10.0);
  std::vector<Eigen::Vector3d> target;
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (i % 2 == 0) {
      target.push_back(T_target_source * source[i] +
                       Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    } else {
      target.emplace_back(far(rng), far(rng), far(rng));  // outlier
    }
  }
  const RansacPoseEstimator ransac({.iterations = 200,
                                    .inlier_tolerance_m = 0.05,
                                    .stop_inlier_ratio = 0.9,
                                    .min_inliers = 6,
                                    .seed = 1});
  const PoseEstimate estimate = ransac.Estimate(source, target);
  ASSERT_TRUE(estimate.success);
  EXPECT_GE(estimate.inlier_count, 95);
  EXPECT_LE(estimate.inlier_count, 102);
  EXPECT_EQ(estimate.inlier_count, static_cast<int>(estimate.inliers.size()));
  int wrong = 0;
  for (const int i : estimate.inliers) wrong += i % 2;
  EXPECT_LE(wrong, 2);
  EXPECT_LT((estimate.T_target_source.translation() - T_target_source.translation()).norm(), 0.01);
  EXPECT_LT(
      Eigen::AngleAxisd(estimate.T_target_source.linear().transpose() * T_target_source.linear())
          .angle(),
      1e-3);

  // Same seed, same answer.
  const PoseEstimate again = ransac.Estimate(source, target);
  EXPECT_EQ(again.inliers, estimate.inliers);
}

TEST(RansacPoseEstimator, TooFewInliersIsAFailureValue) {
  std::mt19937_64 rng(4);
  const std::vector<Eigen::Vector3d> source = RandomPoints(30, rng);
  const std::vector<Eigen::Vector3d> target = RandomPoints(30, rng);  // unrelated
  const PoseEstimate estimate =
      RansacPoseEstimator({.inlier_tolerance_m = 0.01}).Estimate(source, target);
  EXPECT_FALSE(estimate.success);
  EXPECT_TRUE(RansacPoseEstimator({}).Estimate({}, {}).inliers.empty());
}

TEST(RansacPoseEstimator, RejectsBadSettingsNamingTheField) {
  try {
    RansacPoseEstimator({.inlier_tolerance_m = -1.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inlier_tolerance_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace vtrb::localization
