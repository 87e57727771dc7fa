#include "localization/matching/descriptor_matcher.h"

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// The two nearest neighbours of one feature: indices (-1 when none) and distances.
struct Nearest {
  int best = -1;
  float best_distance = std::numeric_limits<float>::infinity();
  float second_distance = std::numeric_limits<float>::infinity();

  void Offer(int index, float distance) {
    if (distance < best_distance) {
      second_distance = best_distance;
      best_distance = distance;
      best = index;
    } else if (distance < second_distance) {
      second_distance = distance;
    }
  }
};

/// Checks that the descriptors of both sides can be compared.
void CheckCompatible(const Features& query, const Features& train) {
  if (query.descriptors.empty() || train.descriptors.empty()) return;
  if (query.descriptors.type() != train.descriptors.type() ||
      query.descriptors.cols != train.descriptors.cols) {
    throw InputError("matching: descriptors differ in type or length (" + query.kind + " vs " +
                     train.kind + ")");
  }
  if (query.descriptors.type() != CV_32F && query.descriptors.type() != CV_8U) {
    throw InputError("matching: descriptors must be CV_32F or CV_8U");
  }
}

/// Descriptor distance of query row i and train row j: L2 (float) or Hamming (binary), through
/// OpenCV's vectorised kernels.
float Distance(const cv::Mat& query, int i, const cv::Mat& train, int j) {
  if (query.type() == CV_32F) {
    return std::sqrt(cv::hal::normL2Sqr_(query.ptr<float>(i), train.ptr<float>(j), query.cols));
  }
  return static_cast<float>(
      cv::hal::normHamming(query.ptr<std::uint8_t>(i), train.ptr<std::uint8_t>(j), query.cols));
}

}  // namespace

DescriptorMatcher::DescriptorMatcher(const Config& config) : config_(config) {
  if (!(config.ratio > 0.0 && config.ratio <= 1.0)) {
    throw InputError("matching: field 'ratio' must be in (0, 1]");
  }
  if (!(config.max_distance > 0.0)) {
    throw InputError("matching: field 'max_distance' must be > 0");
  }
}

Matches DescriptorMatcher::Match(const Features& query, const Features& train) const {
  // Every train feature is a candidate for every query feature.
  std::vector<std::optional<Eigen::Vector2f>> everywhere;
  return MatchGuided(query, train, everywhere, std::numeric_limits<double>::infinity());
}

Matches DescriptorMatcher::MatchGuided(
    const Features& query, const Features& train,
    const std::vector<std::optional<Eigen::Vector2f>>& predicted_query_px, double radius_px) const {
  CheckCompatible(query, train);
  const int n_query = query.descriptors.rows;
  const int n_train = train.descriptors.rows;
  if (n_query == 0 || n_train == 0) return {};
  const bool guided = std::isfinite(radius_px);
  if (guided && predicted_query_px.size() != static_cast<std::size_t>(n_train)) {
    throw InputError("matching: one predicted pixel per train feature is needed");
  }
  const float radius_squared = static_cast<float>(radius_px * radius_px);

  // Nearest neighbours both ways over the candidate pairs. Unguided float descriptors: all
  // pairs, from OpenCV's vectorised distance matrix; otherwise pair by pair (only the pairs
  // within the radius when guided).
  std::vector<Nearest> of_query(n_query);
  std::vector<Nearest> of_train(n_train);
  if (!guided && query.descriptors.type() == CV_32F) {
    cv::Mat distances;
    cv::batchDistance(query.descriptors, train.descriptors, distances, CV_32F, cv::noArray(),
                      cv::NORM_L2);
    for (int i = 0; i < n_query; ++i) {
      const float* row = distances.ptr<float>(i);
      for (int j = 0; j < n_train; ++j) {
        of_query[i].Offer(j, row[j]);
        of_train[j].Offer(i, row[j]);
      }
    }
  } else {
    for (int j = 0; j < n_train; ++j) {
      if (guided && !predicted_query_px[j]) continue;
      for (int i = 0; i < n_query; ++i) {
        if (guided &&
            (query.keypoints[i] - *predicted_query_px[j]).squaredNorm() > radius_squared) {
          continue;
        }
        const float distance = Distance(query.descriptors, i, train.descriptors, j);
        of_query[i].Offer(j, distance);
        of_train[j].Offer(i, distance);
      }
    }
  }

  // Keep the pairs that pass the ratio test, the distance limit and the mutual check.
  Matches matches;
  for (int i = 0; i < n_query; ++i) {
    const Nearest& nearest = of_query[i];
    if (nearest.best < 0) continue;
    if (nearest.best_distance > config_.max_distance) continue;
    if (std::isfinite(nearest.second_distance) &&
        nearest.best_distance >= config_.ratio * nearest.second_distance) {
      continue;
    }
    if (config_.mutual && of_train[nearest.best].best != i) continue;
    matches.push_back({.query = i, .train = nearest.best, .distance = nearest.best_distance});
  }
  return matches;
}

DescriptorMatcher::Config MatcherConfigFor(std::string_view feature_kind) {
  DescriptorMatcher::Config config;
  // Learned descriptors (the U-Net's, or a TorchScript model's) are matched by the mutual check
  // alone, as the paper does.
  if (feature_kind == "learned" || feature_kind == "torchscript") config.ratio = 1.0;
  return config;
}

}  // namespace vtrb::localization
