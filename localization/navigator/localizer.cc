#include "localization/navigator/localizer.h"

#include <algorithm>
#include <limits>

#include "localization/vo/visual_odometry.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {

Localizer::Localizer(const PoseGraph& map, const robot::StereoRig& rig, const Config& config)
    : map_(map),
      rig_(rig),
      config_(config),
      matcher_(config.matcher),
      ransac_(config.ransac),
      T_map_vertex_(map.RunPoses(PoseGraph::kTeachRun)) {
  if (config.search_vertices < 0) {
    throw InputError("localizer: field 'search_vertices' must be >= 0");
  }
  if (!(config.guided_radius_px > 0.0)) {
    throw InputError("localizer: field 'guided_radius_px' must be > 0");
  }
  if (!(config.rematch_radius_px >= 0.0)) {
    throw InputError("localizer: field 'rematch_radius_px' must be >= 0");
  }
  CheckMatchRefinementConfig(config.refinement);
  if (T_map_vertex_.empty()) throw InputError("localizer: the map has no teach run");
}

std::uint32_t Localizer::NearestVertex(const Eigen::Vector3d& position_map,
                                       std::optional<std::uint32_t> near_index) const {
  // The range searched: around the hint, or everywhere.
  const int count = static_cast<int>(T_map_vertex_.size());
  int first = 0;
  int last = count - 1;
  if (near_index) {
    const int reach = 2 * config_.search_vertices + 2;
    first = std::max(0, static_cast<int>(*near_index) - reach);
    last = std::min(count - 1, static_cast<int>(*near_index) + reach);
  }
  // Nearest by planar distance.
  std::uint32_t nearest = static_cast<std::uint32_t>(first);
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (int index = first; index <= last; ++index) {
    const double distance =
        (T_map_vertex_[index].translation() - position_map).head<2>().squaredNorm();
    if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = static_cast<std::uint32_t>(index);
    }
  }
  return nearest;
}

Matches Localizer::MatchVertex(const StereoFeatures& live, const Pose3& T_map_live_prior, int index,
                               bool guided, double radius_px) const {
  const StereoFeatures& taught =
      map_.vertex({PoseGraph::kTeachRun, static_cast<std::uint32_t>(index)}).features;
  if (!guided) return matcher_.Match(live.features, taught.features);
  // Guided: the vertex's landmarks projected into the live image with the prior.
  const Pose3 T_live_vertex = T_map_live_prior.inverse() * T_map_vertex_[index];
  std::vector<std::optional<Eigen::Vector2f>> predicted(taught.landmarks_vehicle.size());
  for (std::size_t j = 0; j < predicted.size(); ++j) {
    const auto pixel = rig_.ProjectVehicle(T_live_vertex * taught.landmarks_vehicle[j]);
    if (pixel) predicted[j] = Eigen::Vector2f(pixel->u, pixel->v);
  }
  return matcher_.MatchGuided(live.features, taught.features, predicted, radius_px);
}

LocalizationResult Localizer::Localize(const StereoFeatures& live, const Pose3& T_map_live_prior,
                                       std::optional<std::uint32_t> near_index, bool guided) const {
  const LocalizationResult first =
      Pass(live, T_map_live_prior, near_index, guided, config_.guided_radius_px);
  if (!(config_.rematch_radius_px > 0.0) || !first.success) return first;
  // The second pass, guided by the first's estimate, around the vertex it was reported from.
  const Pose3 T_map_estimate = T_map_vertex_[first.vertex.index] * first.T_vertex_live;
  LocalizationResult second =
      Pass(live, T_map_estimate, first.vertex.index, true, config_.rematch_radius_px);
  if (!second.success || second.inliers <= first.inliers) return first;
  second.candidates += first.candidates;
  return second;
}

LocalizationResult Localizer::Pass(const StereoFeatures& live, const Pose3& T_map_live_prior,
                                   std::optional<std::uint32_t> near_index, bool guided,
                                   double radius_px) const {
  const int count = static_cast<int>(T_map_vertex_.size());
  const int nearest = static_cast<int>(NearestVertex(T_map_live_prior.translation(), near_index));

  // The window: the nearest vertex, then its neighbours outwards (ahead first), so that a tie in
  // the per-vertex mode goes to the vertex nearer the prior.
  std::vector<int> order = {nearest};
  for (int step = 1; step <= config_.search_vertices; ++step) {
    if (nearest + step < count) order.push_back(nearest + step);
    if (nearest - step >= 0) order.push_back(nearest - step);
  }

  // Pairs (live landmark, taught landmark in the frame of `frame_index`) of some vertices.
  struct Pairs {
    std::vector<Eigen::Vector3d> source;
    std::vector<Eigen::Vector3d> target;
    std::vector<double> weights;
    std::vector<int> live_index;
  };
  // The matches of every window vertex (in `order`). Learned ones are refined in one call, so
  // that a live keypoint matched at several vertices has its candidates sampled once.
  auto taught_features = [&](int index) -> const StereoFeatures& {
    return map_.vertex({PoseGraph::kTeachRun, static_cast<std::uint32_t>(index)}).features;
  };
  std::vector<Matches> matches;
  for (const int index : order)
    matches.push_back(MatchVertex(live, T_map_live_prior, index, guided, radius_px));
  const bool refine = config_.refinement.radius_px > 0.0 && live.features.field &&
                      live.landmark_at && live.features.descriptors.type() == CV_32F;
  std::vector<std::optional<RefinedMatch>> refined;  // all vertices' matches, in order
  if (refine) {
    std::vector<int> live_index;
    cv::Mat descriptors(0, live.features.descriptors.cols, CV_32F);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const cv::Mat& taught = taught_features(order[k]).features.descriptors;
      for (const Match& match : matches[k]) {
        live_index.push_back(match.query);
        descriptors.push_back(taught.row(match.train));
      }
    }
    if (!live_index.empty()) {
      refined = RefineMatches(live, live_index, descriptors, config_.refinement);
    }
  }
  std::vector<std::size_t> first_match = {0};  // index into `refined` of each vertex's first
  for (const Matches& m : matches) first_match.push_back(first_match.back() + m.size());

  auto add_pairs = [&](std::size_t k, int frame_index, Pairs& pairs) {
    const int index = order[k];
    const StereoFeatures& taught = taught_features(index);
    const Pose3 T_frame_vertex = T_map_vertex_[frame_index].inverse() * T_map_vertex_[index];
    for (std::size_t i = 0; i < matches[k].size(); ++i) {
      const Match& match = matches[k][i];
      const std::optional<RefinedMatch>* refinement =
          refine ? &refined[first_match[k] + i] : nullptr;
      if (refinement && !*refinement) continue;  // no depth at the refined pixel, or ambiguous
      const Eigen::Vector3d& taught_point = taught.landmarks_vehicle[match.train];
      pairs.source.push_back(refinement ? (*refinement)->landmark_vehicle
                                        : live.landmarks_vehicle[match.query]);
      pairs.target.push_back(T_frame_vertex * taught_point);
      // Weighted by range from the vertex that saw the landmark.
      pairs.weights.push_back(RangeWeight(pairs.source.back(), taught_point));
      pairs.live_index.push_back(match.query);
    }
  };
  // Live keypoints among the inlier pairs, each once.
  auto distinct_live = [](const Pairs& pairs, const PoseEstimate& estimate) {
    std::vector<int> live;
    for (const int i : estimate.inliers) live.push_back(pairs.live_index[i]);
    std::sort(live.begin(), live.end());
    return static_cast<int>(std::unique(live.begin(), live.end()) - live.begin());
  };
  const int min_inliers = config_.ransac.min_inliers;

  LocalizationResult best;
  if (config_.joint_window) {
    // One alignment of the pooled window, in the nearest vertex's frame.
    Pairs pairs;
    for (std::size_t k = 0; k < order.size(); ++k) add_pairs(k, nearest, pairs);
    const PoseEstimate estimate = ransac_.Estimate(pairs.source, pairs.target, pairs.weights);
    best.candidates = static_cast<int>(order.size());
    best.matches = static_cast<int>(pairs.source.size());
    best.inliers = estimate.success ? distinct_live(pairs, estimate) : 0;
    best.success = estimate.success && best.inliers >= min_inliers;
    const Pose3 T_map_live =
        best.success ? T_map_vertex_[nearest] * estimate.T_target_source : T_map_live_prior;
    // Reported against the taught vertex nearest the estimate (searched around the window).
    const std::uint32_t reported =
        NearestVertex(T_map_live.translation(), static_cast<std::uint32_t>(nearest));
    best.vertex = VertexId{PoseGraph::kTeachRun, reported};
    best.T_vertex_live = T_map_vertex_[reported].inverse() * T_map_live;
    return best;
  }

  // Each vertex on its own; keep the most inliers.
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int index = order[k];
    Pairs pairs;
    add_pairs(k, index, pairs);
    ++best.candidates;
    const PoseEstimate estimate = ransac_.Estimate(pairs.source, pairs.target, pairs.weights);
    const int inliers = estimate.success ? distinct_live(pairs, estimate) : 0;
    const bool success = estimate.success && inliers >= min_inliers;
    if (best.candidates == 1 || inliers > best.inliers) {
      best.vertex = VertexId{PoseGraph::kTeachRun, static_cast<std::uint32_t>(index)};
      best.matches = static_cast<int>(pairs.source.size());
      best.inliers = inliers;
      best.success = success;
      best.T_vertex_live =
          success ? estimate.T_target_source : T_map_vertex_[index].inverse() * T_map_live_prior;
    }
  }
  return best;
}

Localizer::Config LocalizerConfigFor(const LocalizerSettings& settings,
                                     std::string_view feature_kind) {
  Localizer::Config config;
  config.matcher = MatcherConfigFor(feature_kind);
  if (settings.matcher_ratio) config.matcher.ratio = *settings.matcher_ratio;
  config.matcher.mutual = settings.matcher_mutual;
  config.joint_window = settings.joint_window;
  if (!settings.refine_matches) config.refinement.radius_px = 0.0;
  config.rematch_radius_px = settings.rematch_radius_px;
  config.ransac.min_inliers = settings.min_inliers;
  return config;
}

}  // namespace vtrb::localization
