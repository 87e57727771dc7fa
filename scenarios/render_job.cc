#include "scenarios/render_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "robot/util/input_error.h"
#include "scenarios/image_io.h"
#include "sim/stereo_renderer.h"

namespace vtrb::scenarios {

std::pair<int, int> ParseClockTime(const std::string& text, const std::string& what) {
  int hour = -1;
  int minute = -1;
  char tail = 0;
  const bool shaped = text.size() == 5 && text[2] == ':' &&
                      std::sscanf(text.c_str(), "%2d:%2d%c", &hour, &minute, &tail) == 2;
  if (!shaped || hour < 0 || hour > 23 || minute < 0 || minute > 59) {
    throw InputError(what + ": '" + text + "' is not a time HH:MM (00:00 to 23:59)");
  }
  return {hour, minute};
}

scenes::Route RoutePart(const scenes::Route& world_route, const scenes::RoutePartConfig& part) {
  const double from_m = part.from_m;
  if (from_m >= world_route.Length() - 3.0) {
    throw InputError("route.from_m: " + std::to_string(from_m) +
                     " m leaves less than 3 m of the world's route (" +
                     std::to_string(world_route.Length()) + " m)");
  }
  const double to_m = part.length_m > 0 ? from_m + part.length_m : world_route.Length();
  return scenes::Route(world_route.Section(from_m, to_m));
}

scenes::GeneratedWorld LoadAndGenerateWorld(const std::string& scene,
                                            const std::filesystem::path& directory) {
  const std::filesystem::path file = scenes::ResolveWorldFile(scene);
  // Absolute: MuJoCo resolves the MJCF's texture files against a relative directory wrongly.
  return scenes::GenerateWorld(scenes::LoadWorldDescription(file),
                               std::filesystem::absolute(directory));
}

double DefaultViewPoint(const scenes::Route& route) {
  // Westness of each metre of route: -cos(heading), heading counter-clockwise from east.
  const double length = route.Length();
  std::vector<double> westness;
  for (double s = 0.0; s <= length; s += 1.0) westness.push_back(-std::cos(route.HeadingAt(s)));
  const double best = *std::max_element(westness.begin(), westness.end());
  const double tolerance = 1.0 - std::cos(0.5 * std::numbers::pi / 180.0);

  // The longest run within tolerance of the best; its middle.
  std::size_t best_start = 0;
  std::size_t best_length = 0;
  for (std::size_t i = 0; i < westness.size();) {
    if (westness[i] < best - tolerance) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < westness.size() && westness[j] >= best - tolerance) ++j;
    if (j - i > best_length) {
      best_start = i;
      best_length = j - i;
    }
    i = j;
  }
  return std::min(length, static_cast<double>(best_start) + 0.5 * (best_length - 1));
}

RenderResult RunRender(const RenderRequest& request) {
  // Check every input before anything is written.
  if (request.times.empty()) throw InputError("--time: at least one HH:MM is required");
  std::vector<sim::LocalDateTime> instants;
  for (const std::string& time : request.times) {
    ParseClockTime(time, "--time");
    try {
      instants.push_back(sim::ParseLocalDateTime(request.date + " " + time));
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--date: ") + e.what());
    }
  }
  const std::filesystem::path world_file = scenes::ResolveWorldFile(request.scene);
  const scenes::WorldDescription description = scenes::LoadWorldDescription(world_file);
  if (request.at_m && *request.at_m < 0.0) throw InputError("--at: must be >= 0 metres");
  const sim::SceneLighting scene_lighting(request.lighting);

  // Build the world and put the vehicle on its route.
  std::filesystem::create_directories(request.out);
  const scenes::GeneratedWorld generated =
      scenes::GenerateWorld(description, std::filesystem::absolute(request.out / "world"));
  const double at_m = request.at_m ? *request.at_m : DefaultViewPoint(generated.route);
  if (at_m > generated.route.Length()) {
    throw InputError("--at: " + std::to_string(at_m) + " m is beyond the route's end (" +
                     std::to_string(generated.route.Length()) + " m)");
  }
  sim::World world(generated, request.world);
  world.PlaceOnRoute(at_m);
  sim::StereoCamera camera(world, request.camera);

  // Render each time of day, each a fresh exposure; write both eyes.
  RenderResult result;
  result.at_m = at_m;
  result.gl_renderer = camera.gl_renderer();
  std::vector<robot::StereoFrame> frames;
  double render_ms = 0.0;
  double effects_ms = 0.0;
  auto ms_since = [](std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  };
  for (std::size_t i = 0; i < instants.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const sim::Lighting lighting = scene_lighting.At(instants[i]);
    const double lighting_ms = ms_since(start);
    camera.Reset();
    frames.push_back(camera.Capture(world, lighting));
    render_ms += camera.last_timing().render_ms;
    effects_ms += lighting_ms + camera.last_timing().camera_ms;

    std::string folder = request.times[i];
    folder.erase(2, 1);
    const std::filesystem::path dir = request.out / folder;
    std::filesystem::create_directories(dir);
    WritePng(dir / "left.png", frames.back().left);
    WritePng(dir / "right.png", frames.back().right);
    result.image_dirs.push_back(dir);
  }
  result.mean_render_ms = render_ms / static_cast<double>(instants.size());
  result.mean_effects_ms = effects_ms / static_cast<double>(instants.size());

  // Contact sheet of the left eye, labelled hh:mm.
  std::vector<ContactTile> tiles;
  for (std::size_t i = 0; i < frames.size(); ++i)
    tiles.push_back({&frames[i].left, request.times[i]});
  result.contact_sheet = request.out / "contact_sheet.png";
  WritePng(result.contact_sheet, MakeContactSheet(tiles, 8, 256));
  return result;
}

}  // namespace vtrb::scenarios
