#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "localization/features/features.h"

namespace vtrb::localization {

/// One correspondence between a query feature (the live frame) and a train feature (the map).
struct Match {
  int query = 0;         ///< index into the query Features
  int train = 0;         ///< index into the train Features
  float distance = 0.f;  ///< descriptor distance: L2 for float, Hamming bits for binary
};
using Matches = std::vector<Match>;

/// Descriptor matching by nearest neighbour with Lowe's ratio test and a mutual (cross) check.
/// Distances are L2 for CV_32F descriptors and Hamming for CV_8U (binary) ones.
class DescriptorMatcher {
 public:
  struct Config {
    double ratio = 0.8;  ///< best / second-best distance must be below this, in (0, 1]
    bool mutual = true;  ///< keep a pair only if each is the other's nearest neighbour
    /// Pairs farther apart than this are dropped (descriptor units; infinity keeps all).
    double max_distance = std::numeric_limits<double>::infinity();
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit DescriptorMatcher(const Config& config);

  /// Matches every query feature against all train features. Throws vtrb::InputError when the
  /// descriptors differ in type or length.
  Matches Match(const Features& query, const Features& train) const;

  /// Guided matching: `predicted_query_px[j]` is where train feature j is expected in the query
  /// image (pixels, from a prior pose), empty when it is not expected there. Only query keypoints
  /// within `radius_px` of a train feature's prediction are candidates for it; the ratio test and
  /// the mutual check run over the candidates only.
  Matches MatchGuided(const Features& query, const Features& train,
                      const std::vector<std::optional<Eigen::Vector2f>>& predicted_query_px,
                      double radius_px) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

/// The matcher for a feature kind (extractor_factory.h): the classical kinds keep Lowe's ratio
/// test at 0.8; learned descriptors are matched as the learned pipeline matches them, by their best
/// ZNCC (the nearest neighbour of normalised descriptors) with the mutual check and no ratio test.
/// Their descriptors, bilinear samples of smooth encoder maps, are alike at neighbouring keypoints,
/// so a ratio test rejects correct matches.
DescriptorMatcher::Config MatcherConfigFor(std::string_view feature_kind);

}  // namespace vtrb::localization
