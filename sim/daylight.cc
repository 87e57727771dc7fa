#include "sim/daylight.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vtrb::sim {
namespace {

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

Lighting DaylightLighting(const SunPosition& sun, const DaylightConfig& config) {
  Lighting lighting;
  const auto enu = SunDirectionEnu(sun);
  lighting.to_sun_world = Eigen::Vector3d(enu[0], enu[1], enu[2]);
  const double elevation = sun.elevation_deg;

  // Direct sun: strength grows with elevation (air mass), colour warms near the horizon.
  const double strength = SmoothStep(-0.5, 25.0, elevation);
  const double warmth = 1.0 - SmoothStep(2.0, 20.0, elevation);
  const double r = 0.80 * strength;
  const double g = 0.78 * strength * (1.0 - 0.25 * warmth);
  const double b = 0.72 * strength * (1.0 - 0.55 * warmth);
  lighting.sun_diffuse = {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
  lighting.sun_specular = {static_cast<float>(0.25 * r), static_cast<float>(0.25 * g),
                           static_cast<float>(0.25 * b)};
  lighting.sun_casts_shadows = elevation > 0.0;

  // Sky ambient: full by day, fading through civil (0 to -6 deg) and nautical (-6 to -12) twilight.
  const double day = SmoothStep(-12.0, 10.0, elevation);
  const double sky = 0.015 + 0.30 * day;
  lighting.ambient = {static_cast<float>(sky * 0.95), static_cast<float>(sky),
                      static_cast<float>(sky * 1.12)};

  lighting.headlights_on = elevation < config.headlights_below_elevation_deg;
  return lighting;
}

}  // namespace vtrb::sim
