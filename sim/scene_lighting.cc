#include "sim/scene_lighting.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "robot/util/input_error.h"

namespace vtrb::sim {
namespace {

void Require(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw InputError("lighting: " + field + " must be " + allowed);
}

/// Hours after local midnight.
double ClockHours(const LocalDateTime& when) {
  return when.hour + when.minute / 60.0 + when.second / 3600.0;
}

/// The same date at `hours` after local midnight, 0 <= hours < 24.
LocalDateTime AtHours(const LocalDateTime& date, double hours) {
  LocalDateTime t = date;
  const double seconds = std::clamp(hours * 3600.0, 0.0, 86399.999);
  t.hour = static_cast<int>(seconds / 3600.0);
  t.minute = static_cast<int>((seconds - 3600.0 * t.hour) / 60.0);
  t.second = seconds - 3600.0 * t.hour - 60.0 * t.minute;
  return t;
}

}  // namespace

std::string_view HeadlightModeName(HeadlightMode mode) {
  switch (mode) {
    case HeadlightMode::kAuto:
      return "auto";
    case HeadlightMode::kOn:
      return "on";
    case HeadlightMode::kOff:
      return "off";
  }
  return "auto";
}

HeadlightMode ParseHeadlightMode(std::string_view text, const std::string& what) {
  if (text == "auto") return HeadlightMode::kAuto;
  if (text == "on") return HeadlightMode::kOn;
  if (text == "off") return HeadlightMode::kOff;
  throw InputError(what + ": '" + std::string(text) + "' is not auto, on or off");
}

void SceneLighting::Config::Validate() const {
  Require(std::isfinite(headlights_below_elevation_deg) &&
              std::abs(headlights_below_elevation_deg) <= 90.0,
          "headlights_below_elevation_deg", "in [-90, 90] deg");
  Require(!fog_density_per_m || (*fog_density_per_m >= 0.0 && *fog_density_per_m <= 1.0),
          "fog_density_per_m", "in [0, 1] per metre");
  Require(predawn_fog_peak_density_per_m >= 0.0 && predawn_fog_peak_density_per_m <= 1.0,
          "predawn_fog_peak_density_per_m", "in [0, 1] per metre");
  Require(predawn_fog_peak_before_sunrise_h >= -12.0 && predawn_fog_peak_before_sunrise_h <= 12.0,
          "predawn_fog_peak_before_sunrise_h", "in [-12, 12] h");
  Require(predawn_fog_width_h > 0.0 && predawn_fog_width_h <= 12.0, "predawn_fog_width_h",
          "in (0, 12] h");
  Require(fog_layer_height_m > 0.0 && fog_layer_height_m <= 10000.0, "fog_layer_height_m",
          "in (0, 10000] m");
}

SceneLighting::SceneLighting(const Config& config) : config_(config) {
  config_.Validate();
  // Check the place once, so that At() only fails on a bad time.
  try {
    ComputeSunPosition(config_.where, {2021, 1, 1, 12, 0});
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("lighting: ") + e.what());
  }
}

SunPosition SceneLighting::SunAt(const LocalDateTime& when) const {
  return ComputeSunPosition(config_.where, when);
}

std::optional<double> SceneLighting::SunriseHour(const LocalDateTime& when) const {
  // The first upward crossing of the sunrise elevation, found on a 20-minute grid then bisected.
  constexpr double kSunriseElevationDeg = -0.833;
  auto above = [&](double hours) {
    return SunAt(AtHours(when, hours)).elevation_deg - kSunriseElevationDeg;
  };
  double previous = above(0.0);
  for (double hours = 1.0 / 3.0; hours < 24.0; hours += 1.0 / 3.0) {
    const double current = above(hours);
    if (previous < 0.0 && current >= 0.0) {
      double low = hours - 1.0 / 3.0;
      double high = hours;
      for (int i = 0; i < 24; ++i) {
        const double mid = 0.5 * (low + high);
        (above(mid) < 0.0 ? low : high) = mid;
      }
      return 0.5 * (low + high);
    }
    previous = current;
  }
  return std::nullopt;
}

double SceneLighting::FogDensityAt(const LocalDateTime& when) const {
  if (config_.fog_density_per_m) return *config_.fog_density_per_m;
  if (config_.predawn_fog_peak_density_per_m <= 0.0) return 0.0;
  const std::optional<double> sunrise = SunriseHour(when);
  if (!sunrise) return 0.0;
  const double offset_h =
      (ClockHours(when) - (*sunrise - config_.predawn_fog_peak_before_sunrise_h)) /
      config_.predawn_fog_width_h;
  return config_.predawn_fog_peak_density_per_m * std::exp(-0.5 * offset_h * offset_h);
}

Lighting SceneLighting::At(const LocalDateTime& when) const {
  // Sun and sky from the sun's position.
  const SunPosition sun = SunAt(when);
  Lighting lighting = DaylightLighting(
      sun, {.headlights_below_elevation_deg = config_.headlights_below_elevation_deg});

  // Headlights: by the sun in auto, else as forced.
  if (config_.headlights == HeadlightMode::kOn) lighting.headlights_on = true;
  if (config_.headlights == HeadlightMode::kOff) lighting.headlights_on = false;

  // Fog coloured like the horizon sky.
  lighting.fog_density_per_m = FogDensityAt(when);
  lighting.fog_rgb = lighting.sky_horizon;
  lighting.fog_layer_height_m = config_.fog_layer_height_m;
  return lighting;
}

Lighting SceneLighting::At(const LocalDateTime& start, std::int64_t t_ns) const {
  return At(AddSeconds(start, static_cast<double>(t_ns) * 1e-9));
}

LocalDateTime AddSeconds(const LocalDateTime& when, double seconds) {
  // Whole days through the calendar, the rest on the clock.
  using namespace std::chrono;
  const double total = ClockHours(when) * 3600.0 + seconds;
  const double days = std::floor(total / 86400.0);
  const double in_day = total - days * 86400.0;
  const sys_days date =
      sys_days(year_month_day(year(when.year), month(when.month), day(when.day))) +
      std::chrono::days(static_cast<int>(days));
  const year_month_day ymd(date);
  LocalDateTime t = AtHours(when, in_day / 3600.0);
  t.year = static_cast<int>(ymd.year());
  t.month = static_cast<int>(static_cast<unsigned>(ymd.month()));
  t.day = static_cast<int>(static_cast<unsigned>(ymd.day()));
  return t;
}

}  // namespace vtrb::sim
