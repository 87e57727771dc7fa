#include "scenarios/pose_error.h"

#include <algorithm>
#include <stdexcept>

#include "robot/util/statistics.h"

namespace vtrb::scenarios {

MapDrift MapDriftOf(const std::vector<Pose3>& T_map_vertex,
                    const std::vector<Pose3>& T_world_vertex, double window_m) {
  if (T_map_vertex.size() != T_world_vertex.size()) {
    throw std::invalid_argument("MapDriftOf: as many map poses as true ones");
  }
  if (!(window_m > 0.0)) throw std::invalid_argument("MapDriftOf: window_m > 0");
  // True travel from the first vertex to each.
  std::vector<double> travel(T_world_vertex.size(), 0.0);
  for (std::size_t i = 1; i < travel.size(); ++i) {
    travel[i] = travel[i - 1] + (T_world_vertex[i].translation().head<2>() -
                                 T_world_vertex[i - 1].translation().head<2>())
                                    .norm();
  }
  MapDrift drift;
  drift.window_m = window_m;
  std::vector<double> percents;
  // The window's far end only moves forward: it is past its start after every window.
  std::size_t end = 0;
  for (std::size_t start = 0; start < travel.size(); ++start) {
    while (end < travel.size() && travel[end] - travel[start] < window_m) ++end;
    if (end == travel.size()) break;
    const double length = travel[end] - travel[start];
    const PlanarError error = PlanarErrorOf(T_world_vertex[start].inverse() * T_world_vertex[end],
                                            T_map_vertex[start].inverse() * T_map_vertex[end]);
    const double percent = 100.0 * error.m / length;
    if (percents.empty() || percent > drift.max_percent) {
      drift.max_percent = percent;
      drift.max_m = error.m;
      drift.at_m = travel[start];
    }
    percents.push_back(percent);
  }
  drift.windows = static_cast<int>(percents.size());
  drift.median_percent = Median(percents);
  return drift;
}

}  // namespace vtrb::scenarios
