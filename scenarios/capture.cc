#include "scenarios/capture.h"

namespace vtrb::scenarios {

sim::SceneLighting MakeSceneLighting(const sim::GeoLocation& place, const std::string& headlights,
                                     std::optional<double> fog_density_per_m,
                                     const std::string& headlights_field) {
  sim::SceneLighting::Config config;
  config.where = place;
  config.headlights = sim::ParseHeadlightMode(headlights, headlights_field);
  config.fog_density_per_m = fog_density_per_m;
  return sim::SceneLighting(config);
}

sim::CameraEffects MakeCameraEffects(std::uint64_t noise_seed, bool enabled) {
  sim::CameraEffects::Config config;
  config.noise.seed = noise_seed;
  config.flare.enabled = config.exposure.enabled = config.noise.enabled = enabled;
  return sim::CameraEffects(config);
}

robot::StereoFrame Capture(const sim::World& world, sim::StereoRenderer& renderer,
                           const sim::SceneLighting& lighting, const sim::LocalDateTime& start,
                           std::int64_t t_ns, sim::CameraEffects& effects) {
  const sim::Lighting light = lighting.At(start, t_ns);
  robot::StereoFrame frame = renderer.Render(world, light);
  frame.t_ns = t_ns;
  effects.Apply(sim::LocateSunInEyes(world, light), frame);
  return frame;
}

}  // namespace vtrb::scenarios
