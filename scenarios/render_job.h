#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/sun.h"
#include "sim/world.h"

namespace vtrb::scenarios {

/// What `vtrbench render` renders: a world at one place on its route, at several local times.
struct RenderRequest {
  std::string scene = "proving_ground";             ///< shipped world name or path to a world YAML
  std::string date = "2021-08-03";                  ///< YYYY-MM-DD, local
  std::vector<std::string> times;                   ///< HH:MM, local
  double at_m = 0.0;                                ///< distance along the world's route, metres
  sim::GeoLocation where{43.7822, -79.4661, -4.0};  ///< UTIAS, Toronto, EDT
  std::filesystem::path out;
  sim::World::Config world;
};

/// What was written.
struct RenderResult {
  std::vector<std::filesystem::path> image_dirs;  ///< out/HHMM, one per time
  std::filesystem::path contact_sheet;            ///< out/contact_sheet.png
  std::string gl_renderer;
  double mean_render_ms = 0.0;  ///< per stereo pair
};

/// Renders left.png and right.png per time into out/HHMM/ and a labelled contact sheet of the left
/// images. Throws vtrb::InputError on a bad world, date or time before writing anything.
RenderResult RunRender(const RenderRequest& request);

/// Parses "HH:MM" (00:00 to 23:59). Throws vtrb::InputError naming `what` and the text.
std::pair<int, int> ParseClockTime(const std::string& text, const std::string& what);

/// Generates a world given by name or file into `directory`.
scenes::GeneratedWorld LoadAndGenerateWorld(const std::string& scene,
                                            const std::filesystem::path& directory);

}  // namespace vtrb::scenarios
