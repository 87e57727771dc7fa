#include "sim/scene_lighting.h"

#include <gtest/gtest.h>

#include "robot/util/input_error.h"

namespace vtrb::sim {
namespace {

LocalDateTime Toronto(int hour, int minute) { return {2021, 8, 3, hour, minute}; }

TEST(SceneLighting, BelowCivilTwilightIsNightWithHeadlightsInAuto) {
  const SceneLighting lighting({});
  for (const auto& [hour, minute] : {std::pair{3, 8}, std::pair{21, 21}, std::pair{23, 30}}) {
    ASSERT_LT(lighting.SunAt(Toronto(hour, minute)).elevation_deg, -6.0);
    const Lighting night = lighting.At(Toronto(hour, minute));
    EXPECT_TRUE(night.headlights_on) << hour << ":" << minute;
    EXPECT_LT(night.ambient[1], 0.03f);
    EXPECT_EQ(night.sun_diffuse[1], 0.0f);
  }
  // Dusk above -6 deg and day: headlights off in auto.
  ASSERT_GT(lighting.SunAt(Toronto(20, 51)).elevation_deg, -6.0);
  EXPECT_FALSE(lighting.At(Toronto(20, 51)).headlights_on);
  const Lighting noon = lighting.At(Toronto(12, 0));
  EXPECT_FALSE(noon.headlights_on);
  EXPECT_GT(noon.ambient[1], 0.25f);
  EXPECT_GT(noon.sun_diffuse[1], 0.5f);

  // Forced on and off.
  EXPECT_TRUE(SceneLighting({.headlights = HeadlightMode::kOn}).At(Toronto(12, 0)).headlights_on);
  EXPECT_FALSE(SceneLighting({.headlights = HeadlightMode::kOff}).At(Toronto(3, 8)).headlights_on);
  // The threshold is configurable.
  EXPECT_TRUE(
      SceneLighting({.headlights_below_elevation_deg = 0.0}).At(Toronto(20, 51)).headlights_on);
}

TEST(SceneLighting, PreDawnFogPeaksBeforeSunrise) {
  const SceneLighting lighting({});
  const SceneLighting::Config& c = lighting.config();
  // Sunrise in Toronto on 3 August 2021: about 06:12 EDT; the sun's centre is 0.833 deg below
  // the horizon then.
  const std::optional<double> sunrise = lighting.SunriseHour(Toronto(0, 0));
  ASSERT_TRUE(sunrise.has_value());
  EXPECT_NEAR(*sunrise, 6.2, 0.1);
  const double seconds = *sunrise * 3600.0;
  const int hour = static_cast<int>(seconds / 3600.0);
  const int minute = static_cast<int>((seconds - hour * 3600.0) / 60.0);
  const LocalDateTime at_sunrise{2021, 8, 3, hour, minute, seconds - hour * 3600.0 - minute * 60.0};
  EXPECT_NEAR(lighting.SunAt(at_sunrise).elevation_deg, -0.833, 0.01);

  // Peak density one peak offset before sunrise; half a width either side is lower; day has none.
  const double peak_h = *sunrise - c.predawn_fog_peak_before_sunrise_h;
  auto at_hours = [&](double h) {
    const int minutes = static_cast<int>(std::lround(h * 60.0));
    return lighting.FogDensityAt(Toronto(minutes / 60, minutes % 60));
  };
  EXPECT_NEAR(at_hours(peak_h), c.predawn_fog_peak_density_per_m,
              0.01 * c.predawn_fog_peak_density_per_m);
  EXPECT_LT(at_hours(peak_h - c.predawn_fog_width_h), 0.7 * c.predawn_fog_peak_density_per_m);
  EXPECT_LT(at_hours(peak_h + c.predawn_fog_width_h), 0.7 * c.predawn_fog_peak_density_per_m);
  EXPECT_LT(lighting.FogDensityAt(Toronto(12, 0)), 1e-9);
  EXPECT_EQ(lighting.At(Toronto(12, 0)).fog_density_per_m, lighting.FogDensityAt(Toronto(12, 0)));

  // A scenario's fixed fog overrides the rule; fog takes the horizon's colour.
  const SceneLighting fixed({.fog_density_per_m = 0.03});
  const Lighting foggy_noon = fixed.At(Toronto(12, 0));
  EXPECT_EQ(foggy_noon.fog_density_per_m, 0.03);
  EXPECT_EQ(foggy_noon.fog_rgb, foggy_noon.sky_horizon);
}

TEST(SceneLighting, PerFrameTimeRollsOverTheClockAndTheDate) {
  const LocalDateTime t = AddSeconds({2021, 12, 31, 23, 59, 30.0}, 60.0);
  EXPECT_EQ(t.year, 2022);
  EXPECT_EQ(t.month, 1);
  EXPECT_EQ(t.day, 1);
  EXPECT_EQ(t.hour, 0);
  EXPECT_EQ(t.minute, 0);
  EXPECT_NEAR(t.second, 30.0, 1e-6);
  // At(start, t_ns) is At(start + t).
  const SceneLighting lighting({});
  const Lighting a = lighting.At(Toronto(5, 0), 90LL * 60 * 1'000'000'000);
  const Lighting b = lighting.At(Toronto(6, 30));
  EXPECT_EQ(a.to_sun_world, b.to_sun_world);
  EXPECT_EQ(a.fog_density_per_m, b.fog_density_per_m);
}

TEST(SceneLighting, BadConfigNamesTheField) {
  try {
    SceneLighting lighting({.fog_density_per_m = -1.0});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fog_density_per_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SceneLighting({.where = {91.0, 0.0, 0.0}}), InputError);
  EXPECT_THROW(ParseHeadlightMode("dim", "--headlights"), InputError);
  EXPECT_EQ(ParseHeadlightMode("on", "--headlights"), HeadlightMode::kOn);
}

}  // namespace
}  // namespace vtrb::sim
