#include "localization/pose/point_alignment.h"

#include <Eigen/SVD>
#include <random>

#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// Indices of the pairs that T maps within `tolerance_m`.
std::vector<int> InliersOf(const Pose3& T_target_source, const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, double tolerance_m) {
  std::vector<int> inliers;
  const double tolerance_squared = tolerance_m * tolerance_m;
  for (std::size_t i = 0; i < source.size(); ++i) {
    if ((target[i] - T_target_source * source[i]).squaredNorm() <= tolerance_squared) {
      inliers.push_back(static_cast<int>(i));
    }
  }
  return inliers;
}

/// The pairs (and weights) at `indices`.
struct Subset {
  std::vector<Eigen::Vector3d> source;
  std::vector<Eigen::Vector3d> target;
  std::vector<double> weights;
};
Subset SubsetOf(const std::vector<int>& indices, const std::vector<Eigen::Vector3d>& source,
                const std::vector<Eigen::Vector3d>& target, const std::vector<double>& weights) {
  Subset subset;
  for (const int i : indices) {
    subset.source.push_back(source[i]);
    subset.target.push_back(target[i]);
    if (!weights.empty()) subset.weights.push_back(weights[i]);
  }
  return subset;
}

}  // namespace

std::optional<Pose3> AlignPoints(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Eigen::Vector3d>& target,
                                 const std::vector<double>& weights) {
  VTRB_CHECK(source.size() == target.size());
  VTRB_CHECK(weights.empty() || weights.size() == source.size());
  if (source.size() < 3) return std::nullopt;
  auto weight = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };

  // Weighted centroids.
  double weight_sum = 0.0;
  Eigen::Vector3d source_centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    weight_sum += weight(i);
    source_centroid += weight(i) * source[i];
    target_centroid += weight(i) * target[i];
  }
  if (!(weight_sum > 0.0)) return std::nullopt;
  source_centroid /= weight_sum;
  target_centroid /= weight_sum;

  // H = sum w (target - c_t)(source - c_s)^T, normalised by the weight sum.
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    H += weight(i) * (target[i] - target_centroid) * (source[i] - source_centroid).transpose();
  }
  H /= weight_sum;

  // R = U diag(1, 1, det(U V^T)) V^T; degenerate when the second singular value vanishes.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d singular = svd.singularValues();
  if (!(singular(1) > 1e-12 * std::max(1.0, singular(0)))) return std::nullopt;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Pose3 T_target_source = Pose3::Identity();
  T_target_source.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T_target_source.translation() = target_centroid - T_target_source.linear() * source_centroid;
  return T_target_source;
}

RansacPoseEstimator::RansacPoseEstimator(const Config& config) : config_(config) {
  auto require = [](bool ok, const char* field, const char* allowed) {
    if (!ok) throw InputError(std::string("ransac: field '") + field + "' must be " + allowed);
  };
  require(config.iterations >= 1, "iterations", ">= 1");
  require(config.inlier_tolerance_m > 0.0, "inlier_tolerance_m", "> 0");
  require(config.stop_inlier_ratio > 0.0 && config.stop_inlier_ratio <= 1.0, "stop_inlier_ratio",
          "in (0, 1]");
  require(config.min_inliers >= 3, "min_inliers", ">= 3");
}

PoseEstimate RansacPoseEstimator::Estimate(const std::vector<Eigen::Vector3d>& source,
                                           const std::vector<Eigen::Vector3d>& target,
                                           const std::vector<double>& weights) const {
  VTRB_CHECK(source.size() == target.size());
  VTRB_CHECK(weights.empty() || weights.size() == source.size());
  PoseEstimate estimate;
  const int n = static_cast<int>(source.size());
  if (n < std::max(3, config_.min_inliers)) return estimate;

  // Hypotheses from 3-point samples; keep the one with the most inliers.
  std::mt19937_64 rng(config_.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> best_inliers;
  Pose3 best_pose = Pose3::Identity();
  const double stop_count = config_.stop_inlier_ratio * n;
  for (estimate.iterations = 0; estimate.iterations < config_.iterations;) {
    ++estimate.iterations;
    int a = pick(rng);
    int b = pick(rng);
    int c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const std::optional<Pose3> hypothesis =
        AlignPoints({source[a], source[b], source[c]}, {target[a], target[b], target[c]});
    if (!hypothesis) continue;
    std::vector<int> inliers = InliersOf(*hypothesis, source, target, config_.inlier_tolerance_m);
    if (inliers.size() > best_inliers.size()) {
      best_inliers = std::move(inliers);
      best_pose = *hypothesis;
      if (best_inliers.size() >= stop_count) break;
    }
  }
  if (static_cast<int>(best_inliers.size()) < config_.min_inliers) return estimate;

  // Refine on all inliers, re-score, and refine once more on the new inlier set.
  for (int round = 0; round < 2; ++round) {
    const Subset subset = SubsetOf(best_inliers, source, target, weights);
    const std::optional<Pose3> refined = AlignPoints(subset.source, subset.target, subset.weights);
    if (!refined) break;
    std::vector<int> inliers = InliersOf(*refined, source, target, config_.inlier_tolerance_m);
    if (inliers.size() < best_inliers.size() && round > 0) break;
    best_pose = *refined;
    best_inliers = std::move(inliers);
  }
  if (static_cast<int>(best_inliers.size()) < config_.min_inliers) return estimate;

  estimate.success = true;
  estimate.T_target_source = best_pose;
  estimate.inlier_count = static_cast<int>(best_inliers.size());
  estimate.inliers = std::move(best_inliers);
  return estimate;
}

}  // namespace vtrb::localization
