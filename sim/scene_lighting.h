// Scene lighting through the day: the sun, sky, headlights and fog for a place and a local time.
//
// Per camera frame of a closed-loop run (simulated time t_ns since the run's local start time):
//
//   const sim::SceneLighting scene_lighting(config.lighting);       // once
//   sim::CameraEffects effects(config.camera);                      // once, seeded
//   ...
//   const sim::Lighting lighting = scene_lighting.At(start, world.t_ns());
//   robot::StereoFrame frame = renderer.Render(world, lighting);
//   effects.Apply(sim::LocateSunInEyes(world, lighting), frame);  // flare, exposure, noise

#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "sim/daylight.h"
#include "sim/stereo_renderer.h"
#include "sim/sun.h"

namespace vtrb::sim {

/// When the Grizzly's headlights shine.
enum class HeadlightMode {
  kAuto,  ///< on while the sun is below SceneLighting::Config::headlights_below_elevation_deg
  kOn,
  kOff,
};

/// "auto", "on" or "off".
std::string_view HeadlightModeName(HeadlightMode mode);
/// Parses "auto", "on" or "off"; throws vtrb::InputError naming `what` otherwise.
HeadlightMode ParseHeadlightMode(std::string_view text, const std::string& what);

/// The light of a scene at a place through the day, for the renderer (sim::Lighting) and the
/// camera effects. Stateless: a closed-loop runner calls At() once per camera frame with the local
/// clock time of that frame (e.g. At(start, t_ns) with the run's start time and simulated time).
///
/// - Sun and sky follow the NOAA sun position (DaylightLighting): warm and weak near the horizon,
///   sky ambient fading to near zero (0.015) through nautical twilight.
/// - Headlights: kAuto switches them on below a sun elevation (default -6 deg, the end of civil
///   twilight); kOn / kOff force them.
/// - Fog (exponential, per metre): a fixed density when `fog_density_per_m` is set (a scenario's
///   fog), otherwise the pre-dawn rule: a Gaussian in local time peaking
///   `predawn_fog_peak_before_sunrise_h` before sunrise with standard deviation
///   `predawn_fog_width_h`. The fog takes the colour of the sky at the horizon, so it is dark at
///   night and bright at dawn.
class SceneLighting {
 public:
  struct Config {
    GeoLocation where{43.7822, -79.4661, -4.0};  ///< UTIAS, Toronto, EDT
    HeadlightMode headlights = HeadlightMode::kAuto;
    double headlights_below_elevation_deg = -6.0;  ///< kAuto: on below this sun elevation
    /// Fixed fog density (per metre, >= 0); unset: the pre-dawn rule below.
    std::optional<double> fog_density_per_m;
    double predawn_fog_peak_density_per_m = 0.05;  ///< 0: no pre-dawn fog
    double predawn_fog_peak_before_sunrise_h = 1.2;
    double predawn_fog_width_h = 0.6;  ///< standard deviation of the Gaussian, hours
    double fog_layer_height_m = 40.0;  ///< thickness of the fog layer the sky is seen through

    /// Throws vtrb::InputError naming the field and its allowed range.
    void Validate() const;
  };

  /// Throws vtrb::InputError when the config is out of range.
  explicit SceneLighting(const Config& config);

  const Config& config() const { return config_; }

  /// Lighting at local clock time `when`.
  Lighting At(const LocalDateTime& when) const;
  /// Lighting `t_ns` nanoseconds of simulated time after local time `start` (days roll over).
  Lighting At(const LocalDateTime& start, std::int64_t t_ns) const;

  /// Sun position at local time `when`.
  SunPosition SunAt(const LocalDateTime& when) const;
  /// Local clock time of sunrise (sun's upper limb on the horizon, elevation -0.833 deg) on the
  /// date of `when`, hours after local midnight; empty when the sun does not rise that day.
  std::optional<double> SunriseHour(const LocalDateTime& when) const;
  /// Fog density at `when`, per metre.
  double FogDensityAt(const LocalDateTime& when) const;

 private:
  Config config_;
};

/// `when` plus `seconds` (>= 0 or < 0), with minutes, hours and days rolled over.
LocalDateTime AddSeconds(const LocalDateTime& when, double seconds);

}  // namespace vtrb::sim
