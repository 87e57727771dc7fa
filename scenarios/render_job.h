#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scenes/route.h"
#include "sim/scene_lighting.h"
#include "sim/stereo_camera.h"
#include "sim/sun.h"
#include "sim/world.h"

namespace vtrb::scenarios {

/// What `vtrbench render` renders: a world at one place on its route, at several local times.
struct RenderRequest {
  std::string scene = "proving_ground";  ///< shipped world name or path to a world YAML
  std::string date = "2021-08-03";       ///< YYYY-MM-DD, local
  std::vector<std::string> times;        ///< HH:MM, local
  /// Distance along the world's route, metres. Unset: the middle of the stretch of route that
  /// faces most nearly west (towards the evening sun, as the paper's path did; DefaultViewPoint).
  std::optional<double> at_m;
  std::filesystem::path out;
  sim::World::Config world;
  /// Place (`lighting.where`), headlights and fog.
  sim::SceneLighting::Config lighting;
  /// The renderer, the camera stage (flare and noise on or off) and the noise seed.
  sim::StereoCamera::Config camera;
};

/// What was written.
struct RenderResult {
  std::vector<std::filesystem::path> image_dirs;  ///< out/HHMM, one per time
  std::filesystem::path contact_sheet;            ///< out/contact_sheet.png
  std::string gl_renderer;
  double at_m = 0.0;             ///< where along the route the images were taken
  double mean_render_ms = 0.0;   ///< per stereo pair
  double mean_effects_ms = 0.0;  ///< lighting, sun location and camera stage per stereo pair
};

/// Renders left.png and right.png per time into out/HHMM/ and a labelled contact sheet of the left
/// images. Throws vtrb::InputError on a bad world, date or time before writing anything.
RenderResult RunRender(const RenderRequest& request);

/// The default place of `render` on a route: the middle of the longest run of 1 m samples whose
/// heading is within 0.5 deg of the most westerly heading on the route, metres along it.
double DefaultViewPoint(const scenes::Route& route);

/// Parses "HH:MM" (00:00 to 23:59). Throws vtrb::InputError naming `what` and the text.
std::pair<int, int> ParseClockTime(const std::string& text, const std::string& what);

/// The part of a world's route a scenario drives: `part.length_m` from `part.from_m` (0: to the
/// end). Throws vtrb::InputError naming route.from_m when it leaves less than 3 m of route.
scenes::Route RoutePart(const scenes::Route& world_route, const scenes::RoutePartConfig& part);

/// Generates a world given by name or file into `directory`.
scenes::GeneratedWorld LoadAndGenerateWorld(const std::string& scene,
                                            const std::filesystem::path& directory);

}  // namespace vtrb::scenarios
