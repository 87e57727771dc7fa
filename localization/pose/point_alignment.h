#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "robot/pose.h"

namespace vtrb::localization {

/// Weighted least-squares rigid alignment of point pairs (Horn/Umeyama by SVD): the T_target_source
/// that minimises sum_i w_i |target_i - T source_i|^2. Weighted centroids, H = sum w (target -
/// c_target)(source - c_source)^T, R = U diag(1, 1, det(U V^T)) V^T (always a proper rotation).
/// `weights` may be empty (all 1). Empty when there are fewer than 3 pairs, the weights sum to
/// zero, or the points are degenerate (collinear).
std::optional<Pose3> AlignPoints(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Eigen::Vector3d>& target,
                                 const std::vector<double>& weights = {});

/// Result of a robust pose estimate; a failure is a value (success false), not an exception.
struct PoseEstimate {
  bool success = false;
  Pose3 T_target_source = Pose3::Identity();
  std::vector<int> inliers;  ///< indices of the inlier pairs, ascending
  int inlier_count = 0;
  int iterations = 0;  ///< RANSAC iterations run
};

/// RANSAC over 3-point minimal samples with the SVD solver, then a weighted refinement on all
/// inliers (re-scored once after refinement).
class RansacPoseEstimator {
 public:
  struct Config {
    int iterations = 200;              ///< most minimal samples tried, >= 1
    double inlier_tolerance_m = 0.25;  ///< |target - T source| for an inlier, metres
    double stop_inlier_ratio = 0.6;    ///< stop early once this share of pairs are inliers
    int min_inliers = 6;               ///< fewer inliers = failure
    std::uint64_t seed = 1;            ///< seed of the sampling generator (one per call)
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit RansacPoseEstimator(const Config& config);

  /// T_target_source from point pairs (same length; metres). `weights` (empty: all 1) weight
  /// the pairs in the solver, not in the inlier count.
  PoseEstimate Estimate(const std::vector<Eigen::Vector3d>& source,
                        const std::vector<Eigen::Vector3d>& target,
                        const std::vector<double>& weights = {}) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace vtrb::localization
