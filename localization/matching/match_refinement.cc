#include "localization/matching/match_refinement.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {

void CheckMatchRefinementConfig(const MatchRefinementConfig& config) {
  if (!(config.radius_px >= 0.0)) throw InputError("refinement: field 'radius_px' must be >= 0");
  if (!(config.step_px > 0.0)) throw InputError("refinement: field 'step_px' must be > 0");
  if (!(config.temperature > 0.0)) {
    throw InputError("refinement: field 'temperature' must be > 0");
  }
  if (config.levels < 0) throw InputError("refinement: field 'levels' must be >= 0");
  if (!(config.max_spread_px >= 0.0)) {
    throw InputError("refinement: field 'max_spread_px' must be >= 0");
  }
}

std::vector<std::optional<RefinedMatch>> RefineMatches(const StereoFeatures& live,
                                                       const std::vector<int>& live_index,
                                                       const cv::Mat& taught_descriptors,
                                                       const MatchRefinementConfig& config) {
  VTRB_CHECK(live.features.field && live.landmark_at);
  VTRB_CHECK(taught_descriptors.rows == static_cast<int>(live_index.size()));
  VTRB_CHECK(taught_descriptors.type() == CV_32F && taught_descriptors.isContinuous());
  std::vector<std::optional<RefinedMatch>> refined(live_index.size());
  if (live_index.empty()) return refined;

  const cv::Size image_size = live.features.field->image_size();

  // Candidate offsets on a square grid through the keypoint.
  std::vector<Eigen::Vector2f> offsets;
  const int steps = static_cast<int>(std::floor(config.radius_px / config.step_px + 1e-9));
  for (int dy = -steps; dy <= steps; ++dy) {
    for (int dx = -steps; dx <= steps; ++dx) {
      offsets.emplace_back(static_cast<float>(dx * config.step_px),
                           static_cast<float>(dy * config.step_px));
    }
  }
  const int per_keypoint = static_cast<int>(offsets.size());

  // The matches of each live keypoint, keypoints in order.
  std::vector<std::pair<int, int>> by_keypoint;  // (live keypoint, match)
  for (std::size_t i = 0; i < live_index.size(); ++i) {
    by_keypoint.emplace_back(live_index[i], static_cast<int>(i));
  }
  std::sort(by_keypoint.begin(), by_keypoint.end());

  // The channels compared: the first `levels` groups.
  const int all_channels = taught_descriptors.cols;
  const std::vector<int> groups = live.features.field->channel_groups();
  const int levels =
      config.levels > 0 ? std::min<int>(config.levels, groups.size()) : groups.size();
  int channels = 0;
  for (int g = 0; g < levels; ++g) channels += groups[g];
  VTRB_CHECK(channels > 0 && channels <= all_channels);
  // Centres and scales rows of `channels` values to unit length: their dot is the ZNCC.
  auto normalise = [channels](Eigen::MatrixXf rows) {
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      rows.row(r).array() -= rows.row(r).mean();
      rows.row(r) /= std::max(rows.row(r).norm(), 1e-12f);
    }
    return rows;
  };
  auto inside = [&](const Eigen::Vector2f& p) {
    return p.x() >= 0.f && p.y() >= 0.f && p.x() <= image_size.width - 1.f &&
           p.y() <= image_size.height - 1.f;
  };

  // Live keypoints a batch at a time: their candidates' descriptors, then each match's ZNCC
  // softmax over its keypoint's candidates.
  constexpr std::size_t kBatchKeypoints = 64;
  using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<double> weights(per_keypoint);
  std::size_t first = 0;
  while (first < by_keypoint.size()) {
    // The next batch of distinct keypoints and its candidate pixels.
    std::vector<int> keypoints;
    std::size_t last = first;
    while (last < by_keypoint.size() &&
           (keypoints.size() < kBatchKeypoints || by_keypoint[last].first == keypoints.back())) {
      if (keypoints.empty() || by_keypoint[last].first != keypoints.back()) {
        keypoints.push_back(by_keypoint[last].first);
      }
      ++last;
    }
    std::vector<Eigen::Vector2f> pixels;
    pixels.reserve(keypoints.size() * per_keypoint);
    for (const int k : keypoints) {
      for (const Eigen::Vector2f& offset : offsets) {
        pixels.push_back(live.features.keypoints[k] + offset);
      }
    }
    // Only the channels compared are sampled.
    const cv::Mat sampled = live.features.field->At(pixels, levels);
    VTRB_CHECK(sampled.type() == CV_32F && sampled.cols == channels && sampled.isContinuous());
    const Eigen::MatrixXf candidates =
        normalise(Eigen::Map<const RowMatrix>(sampled.ptr<float>(), sampled.rows, channels));

    for (std::size_t m = first, slot = 0; m < last; ++m) {
      while (keypoints[slot] != by_keypoint[m].first) ++slot;
      const int match = by_keypoint[m].second;
      const Eigen::VectorXf taught = normalise(Eigen::Map<const Eigen::RowVectorXf>(
                                                   taught_descriptors.ptr<float>(match), channels))
                                         .transpose();
      const Eigen::VectorXf zncc =
          candidates.middleRows(slot * per_keypoint, per_keypoint) * taught;

      // Softmax over the candidates inside the image (weight 0 outside); its weighted mean.
      const Eigen::Vector2f* candidate = pixels.data() + slot * per_keypoint;
      float best = -std::numeric_limits<float>::infinity();
      for (int c = 0; c < per_keypoint; ++c) {
        if (inside(candidate[c])) best = std::max(best, zncc[c]);
      }
      double sum = 0.0;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (int c = 0; c < per_keypoint; ++c) {
        weights[c] = inside(candidate[c]) ? std::exp((zncc[c] - best) / config.temperature) : 0.0;
        sum += weights[c];
        mean += weights[c] * candidate[c].cast<double>();
      }
      if (!(sum > 0.0)) continue;
      mean /= sum;
      if (config.max_spread_px > 0.0) {
        // The softmax's spread about its mean: wide where the descriptors cannot tell the
        // candidates apart (a ridge along an edge, a flat patch).
        double spread = 0.0;
        for (int c = 0; c < per_keypoint; ++c) {
          spread += weights[c] * (candidate[c].cast<double>() - mean).squaredNorm();
        }
        if (std::sqrt(spread / sum) > config.max_spread_px) continue;
      }
      const Eigen::Vector2f pixel = mean.cast<float>();
      if (const std::optional<Eigen::Vector3d> landmark = live.landmark_at(pixel)) {
        refined[match] = RefinedMatch{pixel, *landmark};
      }
    }
    first = last;
  }
  return refined;
}

}  // namespace vtrb::localization
