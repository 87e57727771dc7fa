#include "localization/navigator/localizer.h"

#include <limits>

#include "localization/vo/visual_odometry.h"
#include "robot/input_error.h"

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

LocalizationResult Localizer::Localize(const StereoFeatures& live, const Pose3& T_map_live_prior,
                                       std::optional<std::uint32_t> near_index, bool guided) const {
  LocalizationResult best;
  const int count = static_cast<int>(T_map_vertex_.size());
  const int nearest = static_cast<int>(NearestVertex(T_map_live_prior.translation(), near_index));

  // Try the nearest vertex, then its neighbours outwards (ahead first); keep the most inliers,
  // so that a tie goes to the vertex nearer the prior.
  std::vector<int> order = {nearest};
  for (int step = 1; step <= config_.search_vertices; ++step) {
    if (nearest + step < count) order.push_back(nearest + step);
    if (nearest - step >= 0) order.push_back(nearest - step);
  }
  for (const int index : order) {
    const VertexId id{PoseGraph::kTeachRun, static_cast<std::uint32_t>(index)};
    const StereoFeatures& taught = map_.vertex(id).features;
    ++best.candidates;

    // Match: guided by the vertex's landmarks projected into the live image with the prior.
    Matches matches;
    if (guided) {
      const Pose3 T_live_vertex = T_map_live_prior.inverse() * T_map_vertex_[index];
      std::vector<std::optional<Eigen::Vector2f>> predicted(taught.landmarks_vehicle.size());
      for (std::size_t j = 0; j < predicted.size(); ++j) {
        const auto pixel = rig_.ProjectVehicle(T_live_vertex * taught.landmarks_vehicle[j]);
        if (pixel) predicted[j] = Eigen::Vector2f(pixel->u, pixel->v);
      }
      matches =
          matcher_.MatchGuided(live.features, taught.features, predicted, config_.guided_radius_px);
    } else {
      matches = matcher_.Match(live.features, taught.features);
    }

    // Align the matched landmarks: T_vertex_live.
    std::vector<Eigen::Vector3d> source;
    std::vector<Eigen::Vector3d> target;
    std::vector<double> weights;
    for (const Match& match : matches) {
      source.push_back(live.landmarks_vehicle[match.query]);
      target.push_back(taught.landmarks_vehicle[match.train]);
      weights.push_back(RangeWeight(source.back(), target.back()));
    }
    const PoseEstimate estimate = ransac_.Estimate(source, target, weights);
    const int inliers = estimate.success ? estimate.inlier_count : 0;
    if (best.candidates == 1 || inliers > best.inliers) {
      best.vertex = id;
      best.matches = static_cast<int>(matches.size());
      best.inliers = inliers;
      best.success = estimate.success;
      best.T_vertex_live = estimate.success ? estimate.T_target_source
                                            : T_map_vertex_[index].inverse() * T_map_live_prior;
    }
  }
  return best;
}

}  // namespace vtrb::localization
