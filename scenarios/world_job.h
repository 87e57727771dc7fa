#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

namespace vtrb::scenarios {

/// What `vtrbench world` does: generate a world, check its route, and draw a map of it.
struct WorldRequest {
  std::string scene;                  ///< world name or YAML file
  std::optional<std::uint64_t> seed;  ///< overrides the description's seed
  std::filesystem::path out;          ///< generated files, world.json and map.png go here
};

/// Generates the world into `out`, checks that its route is drivable, writes `out/map.png` (a
/// top-down map: terrain shading, obstacles, the route) and `out/world.json`, and returns the
/// JSON: name, seed, route length, object and obstacle counts, clearance, slopes, curvature,
/// drivable, problems and generation time. Throws vtrb::InputError on a bad description.
nlohmann::json RunWorld(const WorldRequest& request);

}  // namespace vtrb::scenarios
