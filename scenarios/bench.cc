#include "scenarios/bench.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "robot/input_error.h"
#include "scenarios/render_job.h"
#include "sim/daylight.h"
#include "sim/stereo_renderer.h"

namespace vtrb::scenarios {
namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

std::map<std::string, double> RunBench(const BenchRequest& request) {
  if (request.features != "sift" && request.features != "orb" && request.features != "learned") {
    throw InputError("--features: must be sift, orb or learned, not '" + request.features + "'");
  }
  if (request.frames < 3) throw InputError("bench: frames must be >= 3");

  // A world with the camera at the requested size (focal length scaled with the width).
  sim::World::Config config;
  config.rig.width = request.width;
  config.rig.height = request.height;
  config.rig.focal_px *= request.width / 512.0;
  const scenes::GeneratedWorld generated = LoadAndGenerateWorld(request.scene, request.work_dir);
  sim::World world(generated, config);
  world.PlaceOnRoute(0.0);
  sim::StereoRenderer renderer(world, {});
  const sim::Lighting noon =
      sim::DaylightLighting(sim::ComputeSunPosition({43.7822, -79.4661, -4.0},
                                                    sim::ParseLocalDateTime("2021-08-03 12:00")),
                            {});

  // Drive along the route, rendering at 10 Hz; time the renders and the physics separately.
  std::vector<double> render_ms;
  std::vector<double> physics_ms;
  world.SetTwist({.linear_mps = 0.8, .angular_radps = 0.0});
  renderer.Render(world, noon);  // warm-up: first use uploads textures
  for (int i = 0; i < request.frames; ++i) {
    auto start = std::chrono::steady_clock::now();
    world.StepFor(100'000'000);
    physics_ms.push_back(MillisecondsSince(start));
    start = std::chrono::steady_clock::now();
    renderer.Render(world, noon);
    render_ms.push_back(MillisecondsSince(start));
  }
  const double steps_per_tick = 100'000'000.0 / config.timestep_ns;
  return {{"render_ms", Median(render_ms)},
          {"physics_steps_per_s", steps_per_tick / (Median(physics_ms) * 1e-3)}};
}

}  // namespace vtrb::scenarios
