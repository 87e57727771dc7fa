#include "sim/sky.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "robot/util/input_error.h"
#include "sim/sun.h"

namespace vtrb::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Direction of the sun (or any direction) from its elevation and its azimuth, degrees; the
// azimuth here is measured from +x (east) counter-clockwise towards +y (north).
Eigen::Vector3d Direction(double elevation_deg, double azimuth_deg) {
  const double el = elevation_deg * kDeg;
  const double az = azimuth_deg * kDeg;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

// Luminance (cd/m^2 or lux) of a linear Rec. 709 colour.
double Luminance(const Eigen::Vector3f& rgb) {
  return 0.2126 * rgb.x() + 0.7152 * rgb.y() + 0.0722 * rgb.z();
}

// Chromaticity (x, y) of a linear Rec. 709 colour (RGB -> XYZ, D65).
std::array<double, 2> Chromaticity(const Eigen::Vector3f& rgb) {
  const double x = 0.4124564 * rgb.x() + 0.3575761 * rgb.y() + 0.1804375 * rgb.z();
  const double y = 0.2126729 * rgb.x() + 0.7151522 * rgb.y() + 0.0721750 * rgb.z();
  const double z = 0.0193339 * rgb.x() + 0.1191920 * rgb.y() + 0.9503041 * rgb.z();
  return {x / (x + y + z), y / (x + y + z)};
}

Sky::Config NoNightConfig(double turbidity) {
  Sky::Config config;
  config.turbidity = turbidity;
  config.night_sky_zenith_luminance_cd_m2 = 0.0;
  return config;
}

// Brute-force E(n) = integral over the sphere of Radiance(w) max(0, n . w) dw, for several normals
// at once: midpoint rule on 512 azimuths x 256 bands of equal height in z (the horizon falls on a
// band edge; 1024 x 512 changes the results by < 0.02%).
std::vector<Eigen::Vector3d> BruteForceIrradiance(const Sky& sky,
                                                  const std::vector<Eigen::Vector3d>& normals) {
  constexpr int kAzimuths = 512;
  constexpr int kBands = 256;
  const double cell = (2.0 / kBands) * (2.0 * kPi / kAzimuths);
  std::vector<Eigen::Vector3d> units;
  for (const Eigen::Vector3d& n : normals) units.push_back(n.normalized());
  std::vector<Eigen::Vector3d> irradiance(normals.size(), Eigen::Vector3d::Zero());
  std::vector<double> weights(normals.size());
  for (int band = 0; band < kBands; ++band) {
    const double z = -1.0 + 2.0 * (band + 0.5) / kBands;
    const double r = std::sqrt(1.0 - z * z);
    for (int step = 0; step < kAzimuths; ++step) {
      const double phi = 2.0 * kPi * (step + 0.5) / kAzimuths;
      const Eigen::Vector3d w(r * std::cos(phi), r * std::sin(phi), z);
      bool any = false;
      for (std::size_t i = 0; i < units.size(); ++i) {
        weights[i] = std::max(0.0, units[i].dot(w)) * cell;
        any = any || weights[i] > 0.0;
      }
      if (!any) continue;
      const Eigen::Vector3d radiance = sky.Radiance(w).cast<double>();
      for (std::size_t i = 0; i < units.size(); ++i) irradiance[i] += radiance * weights[i];
    }
  }
  return irradiance;
}

TEST(SkyConfig, DefaultsAreValid) {
  const Sky::Config config;
  EXPECT_NO_THROW(config.Validate());
  EXPECT_DOUBLE_EQ(config.turbidity, 3.0);
  EXPECT_DOUBLE_EQ(config.ground_albedo, 0.2);
  EXPECT_DOUBLE_EQ(config.urban_sky_glow_zenith_luminance_cd_m2, 0.0);
}

TEST(SkyConfig, ValidateRejectsBadFieldsNamingThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expect_rejected = [](const Sky::Config& config, const std::string& field) {
    try {
      config.Validate();
      ADD_FAILURE() << field << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
    EXPECT_THROW(Sky(Eigen::Vector3d::UnitZ(), config), InputError) << field;
  };
  for (const double bad : {1.99, 10.01, nan}) {
    Sky::Config config;
    config.turbidity = bad;
    expect_rejected(config, "turbidity");
  }
  for (const double bad : {-0.01, 1.01, nan}) {
    Sky::Config config;
    config.ground_albedo = bad;
    expect_rejected(config, "ground_albedo");
  }
  for (const double bad : {-1e-6, 0.011, nan}) {
    Sky::Config config;
    config.night_sky_zenith_luminance_cd_m2 = bad;
    expect_rejected(config, "night_sky_zenith_luminance_cd_m2");
  }
  for (const double bad : {-1e-6, 1.01, nan}) {
    Sky::Config config;
    config.urban_sky_glow_zenith_luminance_cd_m2 = bad;
    expect_rejected(config, "urban_sky_glow_zenith_luminance_cd_m2");
  }
  // The ends of the ranges are allowed.
  Sky::Config edges;
  edges.turbidity = 2.0;
  edges.ground_albedo = 1.0;
  edges.night_sky_zenith_luminance_cd_m2 = 0.01;
  edges.urban_sky_glow_zenith_luminance_cd_m2 = 1.0;
  EXPECT_NO_THROW(edges.Validate());
}

TEST(Sky, RejectsBadSunDirectionAndTableSize) {
  const Sky::Config config;
  EXPECT_THROW(Sky(Eigen::Vector3d::Zero(), config), InputError);
  EXPECT_THROW(Sky(Eigen::Vector3d(std::nan(""), 0.0, 1.0), config), InputError);
  const Sky sky(Direction(30.0, 0.0), config);
  EXPECT_THROW(sky.BakeLatLong(0, 8), InputError);
  EXPECT_THROW(sky.BakeLatLong(8, 0), InputError);
  EXPECT_THROW(sky.BakeLatLong(16385, 8), InputError);
}

// The zenith's luminance and chromaticity are Preetham's formulas, computed here independently.
TEST(Sky, ZenithMatchesPreethamFormulas) {
  struct Case {
    double turbidity;
    double sun_zenith_deg;
  };
  for (const Case c : {Case{3.0, 30.0}, Case{3.0, 60.0}, Case{2.0, 45.0}, Case{6.0, 20.0}}) {
    const double t = c.turbidity;
    const double theta = c.sun_zenith_deg * kDeg;
    const double chi = (4.0 / 9.0 - t / 120.0) * (kPi - 2.0 * theta);
    const double expected_cd_m2 =
        1000.0 * ((4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192);
    const double t3 = theta * theta * theta;
    const double t2 = theta * theta;
    const double expected_x = t * t * (0.00166 * t3 - 0.00375 * t2 + 0.00209 * theta) +
                              t * (-0.02903 * t3 + 0.06377 * t2 - 0.03202 * theta + 0.00394) +
                              (0.11693 * t3 - 0.21196 * t2 + 0.06052 * theta + 0.25886);
    const double expected_y = t * t * (0.00275 * t3 - 0.00610 * t2 + 0.00317 * theta) +
                              t * (-0.04214 * t3 + 0.08970 * t2 - 0.04153 * theta + 0.00516) +
                              (0.15346 * t3 - 0.26756 * t2 + 0.06670 * theta + 0.26688);

    const Sky sky(Direction(90.0 - c.sun_zenith_deg, 70.0), NoNightConfig(t));
    const Eigen::Vector3f zenith = sky.Radiance(Eigen::Vector3d::UnitZ());
    SCOPED_TRACE("T = " + std::to_string(t) + ", sun zenith " + std::to_string(c.sun_zenith_deg));
    EXPECT_NEAR(Luminance(zenith), expected_cd_m2, 1e-4 * expected_cd_m2);
    const auto xy = Chromaticity(zenith);
    EXPECT_NEAR(xy[0], expected_x, 1e-4);
    EXPECT_NEAR(xy[1], expected_y, 1e-4);
  }
  // A value worked by hand: T = 3, sun zenith 30 deg gives 10.413 kcd/m^2.
  const Sky sky(Direction(60.0, 0.0), NoNightConfig(3.0));
  EXPECT_NEAR(Luminance(sky.Radiance(Eigen::Vector3d::UnitZ())), 10413.0, 2.0);
}

// Perez features of a clear sky: brightest around the sun, darkest about 90 deg from it, and
// brighter at the horizon opposite the sun than at the zenith.
TEST(Sky, ClearSkyIsBrightestNearTheSunAndBrightensAtTheHorizon) {
  const double sun_azimuth = 30.0;
  const Sky sky(Direction(40.0, sun_azimuth), NoNightConfig(3.0));
  double brightest = 0.0;
  Eigen::Vector3d brightest_direction = Eigen::Vector3d::Zero();
  for (double el = 0.5; el < 90.0; el += 1.0) {
    for (double az = 0.0; az < 360.0; az += 1.0) {
      const double luminance = Luminance(sky.Radiance(Direction(el, az)));
      if (luminance > brightest) {
        brightest = luminance;
        brightest_direction = Direction(el, az);
      }
    }
  }
  const double from_sun_deg =
      std::acos(std::clamp(brightest_direction.dot(sky.to_sun_world()), -1.0, 1.0)) / kDeg;
  EXPECT_LT(from_sun_deg, 3.0);

  const double zenith = Luminance(sky.Radiance(Eigen::Vector3d::UnitZ()));
  const double horizon_opposite = Luminance(sky.Radiance(Direction(2.0, sun_azimuth + 180.0)));
  const double horizon_at_sun = Luminance(sky.Radiance(Direction(2.0, sun_azimuth)));
  // 90 deg from the sun in its vertical plane, on the far side of the zenith.
  const double dark = Luminance(sky.Radiance(Direction(40.0, sun_azimuth + 180.0)));
  EXPECT_GT(horizon_opposite, 1.1 * zenith);
  EXPECT_GT(horizon_at_sun, horizon_opposite);
  EXPECT_LT(dark, zenith);
  EXPECT_LT(dark, horizon_opposite);
  EXPECT_GT(brightest, 3.0 * dark);
}

// Horizontal global illuminance against the clear-sky reference (sky.md): USNO Circular 171
// (Janiczek & DeYoung 1987) by day and in twilight, plus the natural night sky (7.3e-4 lx) from
// -18 deg on. Bands: 100-115 klx at 60 deg (clear-sky global), factor 1.35 at 30 deg, 1.5 at 5
// deg, 2 in twilight and at night.
TEST(Sky, HorizontalIlluminanceFollowsTheReferenceTable) {
  struct Row {
    double elevation_deg;
    double low_lx;
    double high_lx;
  };
  const double usno_30 = 46297.0;
  const double usno_5 = 4538.0;
  const std::array<Row, 8> rows{{{60.0, 100e3, 115e3},
                                 {30.0, usno_30 / 1.35, usno_30 * 1.35},
                                 {5.0, usno_5 / 1.5, usno_5 * 1.5},
                                 {0.0, 759.0 / 2.0, 759.0 * 2.0},
                                 {-6.0, 3.41 / 2.0, 3.41 * 2.0},
                                 {-12.0, 0.0081 / 2.0, 0.0081 * 2.0},
                                 {-18.0, 1.37e-3 / 2.0, 1.37e-3 * 2.0},
                                 {-40.0, 7.3e-4 / 2.0, 7.3e-4 * 2.0}}};
  for (const Row& row : rows) {
    const Sky sky(Direction(row.elevation_deg, 120.0), Sky::Config{});
    const double global = Luminance(sky.HorizontalGlobalIlluminance());
    EXPECT_GE(global, row.low_lx) << "elevation " << row.elevation_deg;
    EXPECT_LE(global, row.high_lx) << "elevation " << row.elevation_deg;
  }
  // The sunset value also lies in the AMS Glossary's range for the start of civil twilight
  // (410-585 lx) widened by the factor 2 band.
  const Sky sunset(Direction(0.0, 120.0), Sky::Config{});
  EXPECT_LT(Luminance(sunset.HorizontalGlobalIlluminance()), 2.0 * 585.0);
}

// Global (and direct) illuminance rises with the sun at any turbidity.
TEST(Sky, IlluminanceRisesMonotonicallyWithTheSun) {
  for (const double turbidity : {3.0, 2.0, 10.0}) {
    Sky::Config config;
    config.turbidity = turbidity;
    const double step_deg = turbidity == 3.0 ? 0.5 : 1.0;
    double previous_global = 0.0;
    double previous_sky = 0.0;
    double previous_sun = 0.0;
    for (double el = -30.0; el <= 90.0; el += step_deg) {
      const Sky sky(Direction(el, 200.0), config);
      const double global = Luminance(sky.HorizontalGlobalIlluminance());
      const double diffuse = Luminance(sky.HorizontalSkyIlluminance());
      const double sun = Luminance(sky.SunIlluminance());
      const std::string where =
          "T " + std::to_string(turbidity) + " elevation " + std::to_string(el);
      if (el > -18.0) {
        EXPECT_GT(global, previous_global) << where;
      } else {
        EXPECT_GE(global, previous_global * (1.0 - 1e-6)) << where;
      }
      // The sky alone too at T = 3; at T = 2 Preetham's diffuse light is nearly flat by day and
      // dips 3% between 44 and 60 deg.
      if (turbidity == 3.0) {
        EXPECT_GE(diffuse, previous_sky * (1.0 - 1e-6)) << where;
      }
      EXPECT_GE(sun, previous_sun) << where;
      previous_global = global;
      previous_sky = diffuse;
      previous_sun = sun;
    }
  }
}

TEST(Sky, SunIsClearSkyBrightByDayAndSetsOverItsDisc) {
  const Sky noon(Direction(60.0, 0.0), Sky::Config{});
  const double normal = Luminance(noon.SunIlluminance());
  EXPECT_GT(normal, 80e3);
  EXPECT_LT(normal, 100e3);
  // A few klx of global light with the sun 5 deg up.
  const Sky low(Direction(5.0, 0.0), Sky::Config{});
  EXPECT_GT(Luminance(low.HorizontalGlobalIlluminance()), 2e3);
  EXPECT_LT(Luminance(low.HorizontalGlobalIlluminance()), 9e3);

  // Refracted disc: gone once its upper limb sets at -0.833 deg, partly visible just above.
  EXPECT_EQ(Luminance(Sky(Direction(-0.9, 0.0), Sky::Config{}).SunIlluminance()), 0.0);
  const double half = Luminance(Sky(Direction(-0.57, 0.0), Sky::Config{}).SunIlluminance());
  const double full = Luminance(Sky(Direction(0.0, 0.0), Sky::Config{}).SunIlluminance());
  EXPECT_GT(half, 0.0);
  EXPECT_LT(half, full);
  // The disc's radiance is its illuminance over its solid angle while it is whole.
  const double disc_solid_angle = 2.0 * kPi * (1.0 - std::cos(Sky::kSunAngularRadiusRad));
  EXPECT_NEAR(Luminance(noon.SunDiscRadiance()) * disc_solid_angle, normal, 1e-3 * normal);
  // Visible share of the disc: half when its refracted centre is on the horizon (geometric
  // -0.567 deg: 34 arcmin of refraction), whole once its lower limb is up, gone at -0.833 deg.
  auto visible_share = [&](double elevation_deg) {
    const Sky sky(Direction(elevation_deg, 0.0), Sky::Config{});
    return Luminance(sky.SunIlluminance()) / (Luminance(sky.SunDiscRadiance()) * disc_solid_angle);
  };
  EXPECT_NEAR(visible_share(-0.567), 0.5, 0.01);
  EXPECT_NEAR(visible_share(0.3), 1.0, 1e-6);
  EXPECT_GT(visible_share(-0.82), 0.0);
  EXPECT_LT(visible_share(-0.82), 0.01);
  EXPECT_EQ(Luminance(Sky(Direction(-0.834, 0.0), Sky::Config{}).SunIlluminance()), 0.0);
}

// The photometric extinction coefficient c of E_n = 128 klx exp(-c m), m the Kasten & Young air
// mass of the refracted sun: T = 2 matches the IES clear-sky value 0.21 (within 0.19-0.26), T = 3
// is a little hazier (0.27-0.38).
TEST(Sky, SunFollowsBeerLambertThroughTheAirMass) {
  auto extinction = [](double turbidity, double elevation_deg) {
    Sky::Config config;
    config.turbidity = turbidity;
    const Sky sky(Direction(elevation_deg, 0.0), config);
    // Apparent elevation (Saemundsson refraction, as the model) and Kasten & Young (1989).
    const double h = elevation_deg;
    const double apparent = h + 1.02 / std::tan((h + 10.3 / (h + 5.11)) * kDeg) / 60.0;
    const double air_mass =
        1.0 / (std::sin(apparent * kDeg) + 0.50572 * std::pow(apparent + 6.07995, -1.6364));
    return std::log(128000.0 / Luminance(sky.SunIlluminance())) / air_mass;
  };
  for (const double el : {60.0, 30.0, 10.0, 5.0}) {
    EXPECT_GT(extinction(2.0, el), 0.19) << el;
    EXPECT_LT(extinction(2.0, el), 0.26) << el;
    EXPECT_GT(extinction(3.0, el), 0.27) << el;
    EXPECT_LT(extinction(3.0, el), 0.38) << el;
  }
  // Nearly constant along the air mass: slightly lower for the low sun, whose light has lost the
  // most extinguished (blue) wavelengths.
  for (const double t : {2.0, 3.0, 6.0}) {
    const double ratio = extinction(t, 5.0) / extinction(t, 60.0);
    EXPECT_GT(ratio, 0.85) << t;
    EXPECT_LT(ratio, 1.0) << t;
  }
}

TEST(Sky, BlueHourIsBluerAndTheLowSunWarmer) {
  const Sky noon(Direction(60.0, 0.0), Sky::Config{});
  const Sky blue_hour(Direction(-4.0, 0.0), Sky::Config{});
  const Eigen::Vector3f noon_sky = noon.HorizontalSkyIlluminance();
  const Eigen::Vector3f blue_sky = blue_hour.HorizontalSkyIlluminance();
  const Eigen::Vector3f noon_global = noon.HorizontalGlobalIlluminance();
  const Eigen::Vector3f blue_global = blue_hour.HorizontalGlobalIlluminance();
  EXPECT_GT(blue_sky.z() / blue_sky.y(), 1.05 * noon_sky.z() / noon_sky.y());
  EXPECT_GT(blue_global.z() / blue_global.y(), 1.5 * noon_global.z() / noon_global.y());
  const Eigen::Vector3f zenith_noon = noon.Radiance(Eigen::Vector3d::UnitZ());
  const Eigen::Vector3f zenith_blue = blue_hour.Radiance(Eigen::Vector3d::UnitZ());
  EXPECT_GT(zenith_blue.z() / zenith_blue.y(), 1.1 * zenith_noon.z() / zenith_noon.y());

  // Warmer sun near the horizon: r/b at 3 deg well above r/b at 60 deg (compared without
  // dividing: the low sun's blue channel may be 0 after gamut mapping).
  const Eigen::Vector3f high_sun = noon.SunIlluminance();
  const Eigen::Vector3f low_sun = Sky(Direction(3.0, 0.0), Sky::Config{}).SunIlluminance();
  EXPECT_GT(high_sun.z(), 0.0f);
  EXPECT_GT(low_sun.x() * high_sun.z(), 3.0f * high_sun.x() * low_sun.z());
  EXPECT_GT(high_sun.x(), high_sun.z());  // the noon sun is warmer than D65 white too
}

TEST(Sky, GroundIsLambertianUnderTheGlobalLight) {
  for (const double albedo : {0.0, 0.2, 0.7}) {
    for (const double el : {45.0, 2.0, -5.0}) {
      Sky::Config config;
      config.ground_albedo = albedo;
      const Sky sky(Direction(el, 10.0), config);
      const Eigen::Vector3f expected =
          static_cast<float>(albedo / kPi) * sky.HorizontalGlobalIlluminance();
      for (const Eigen::Vector3d& down :
           {Eigen::Vector3d(0.0, 0.0, -1.0), Direction(-1.0, 77.0), Direction(-50.0, 250.0)}) {
        const Eigen::Vector3f ground = sky.Radiance(down);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(ground[c], expected[c], 1e-5f * expected[c] + 1e-12f)
              << "albedo " << albedo << " elevation " << el;
        }
      }
    }
  }
}

TEST(Sky, HorizontalSkyIlluminanceIsTheHemisphereIntegral) {
  for (const double el : {60.0, 10.0, 0.5, -3.0}) {
    const Sky sky(Direction(el, 45.0), Sky::Config{});
    // The upward normal's integral only sees the upper hemisphere.
    const Eigen::Vector3d brute = BruteForceIrradiance(sky, {Eigen::Vector3d::UnitZ()})[0];
    const Eigen::Vector3f grid = sky.HorizontalSkyIlluminance();
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(grid[c], brute[c], 0.005 * brute[c]) << "elevation " << el << " channel " << c;
    }
  }
}

// The L2 SH irradiance against brute-force integration. Nine coefficients cannot carry the sky's
// bright band at the horizon (l >= 4), so the bounds are: each channel within 3% for normals at or
// above the horizontal plane with the sun up; and for every normal, also facing down and in
// twilight, the luminance within 3% and each channel within 5% of the larger of its own and the
// upward normal's irradiance (the downward irradiance is small: ground light only).
TEST(Sky, ShIrradianceMatchesBruteForceIntegration) {
  const std::vector<Eigen::Vector3d> normals{
      Eigen::Vector3d::UnitZ(),      Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(),
      Eigen::Vector3d::UnitY(),      -Eigen::Vector3d::UnitY(), Eigen::Vector3d(1, 1, 1),
      Eigen::Vector3d(-1, 0.5, 0.3), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.4, -1, -0.5)};
  for (const double el : {50.0, 15.0, 0.0, -3.0}) {
    const Sky sky(Direction(el, 20.0), Sky::Config{});
    const std::vector<Eigen::Vector3d> brute = BruteForceIrradiance(sky, normals);
    const Eigen::Vector3d& up = brute[0];
    for (std::size_t i = 0; i < normals.size(); ++i) {
      const Eigen::Vector3f sh = EvaluateIrradianceSh(sky.IrradianceSh(), normals[i]);
      const std::string where =
          "elevation " + std::to_string(el) + " normal (" + std::to_string(normals[i].x()) + ", " +
          std::to_string(normals[i].y()) + ", " + std::to_string(normals[i].z()) + ")";
      const bool upper = normals[i].z() >= 0.0 && el >= 0.0;
      for (int c = 0; c < 3; ++c) {
        if (upper) {
          EXPECT_NEAR(sh[c], brute[i][c], 0.03 * brute[i][c]) << where << " channel " << c;
        }
        EXPECT_NEAR(sh[c], brute[i][c], 0.05 * std::max(brute[i][c], up[c]))
            << where << " channel " << c;
      }
      const double brute_luminance =
          0.2126 * brute[i].x() + 0.7152 * brute[i].y() + 0.0722 * brute[i].z();
      const double up_luminance = 0.2126 * up.x() + 0.7152 * up.y() + 0.0722 * up.z();
      EXPECT_NEAR(Luminance(sh), brute_luminance, 0.03 * std::max(brute_luminance, up_luminance))
          << where;
    }
  }
}

TEST(Sky, LatLongTableFollowsItsLayoutAndPeaksAtTheSun) {
  constexpr int kWidth = 64;
  constexpr int kHeight = 32;
  // Put the sun at the centre of texel (column 5, row 10) and of texel (column 40, row 14).
  for (const auto& [sun_column, sun_row] : {std::pair{5, 10}, std::pair{40, 14}}) {
    const double theta = kPi * (sun_row + 0.5) / kHeight;
    const double phi = 2.0 * kPi * (sun_column + 0.5) / kWidth;
    const Eigen::Vector3d to_sun(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                 std::cos(theta));
    const Sky sky(to_sun, Sky::Config{});
    const std::vector<float> table = sky.BakeLatLong(kWidth, kHeight);
    ASSERT_EQ(table.size(), static_cast<std::size_t>(kWidth * kHeight * 3));
    int brightest = -1;
    double brightest_luminance = -1.0;
    for (int texel = 0; texel < kWidth * kHeight; ++texel) {
      const double luminance =
          Luminance({table[3 * texel], table[3 * texel + 1], table[3 * texel + 2]});
      if (luminance > brightest_luminance) {
        brightest_luminance = luminance;
        brightest = texel;
      }
    }
    EXPECT_EQ(brightest, sun_row * kWidth + sun_column);
  }

  // Layout: row 0 is next to the zenith, the last row is ground, column 0 begins at +x and the
  // azimuth grows towards +y.
  const Sky sky(Direction(35.0, 100.0), Sky::Config{});
  const std::vector<float> table = sky.BakeLatLong(kWidth, kHeight);
  auto texel = [&](int column, int row) {
    const float* p = &table[3 * (static_cast<std::size_t>(row) * kWidth + column)];
    return Eigen::Vector3f(p[0], p[1], p[2]);
  };
  for (const auto& [column, row] : {std::pair{0, 0}, std::pair{15, 7}, std::pair{63, 31}}) {
    const double theta = kPi * (row + 0.5) / kHeight;
    const double phi = 2.0 * kPi * (column + 0.5) / kWidth;
    const Eigen::Vector3f expected = sky.Radiance(
        {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    EXPECT_EQ(texel(column, row), expected);
  }
  EXPECT_EQ(texel(9, kHeight - 1), sky.Radiance(-Eigen::Vector3d::UnitZ()));
  // Column 16 starts at phi = 90 deg: its first texel row near the horizon looks north (+y).
  const Eigen::Vector3f north_horizon = texel(16, kHeight / 2 - 1);
  const Eigen::Vector3f expected_north =
      sky.Radiance(Direction(90.0 - 180.0 * (kHeight / 2 - 0.5) / kHeight, 90.0 + 180.0 / kWidth));
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(north_horizon[c], expected_north[c], 1e-3f * expected_north[c]);
}

// The frame agrees with SunDirectionEnu: a sun at compass bearing 87.1875 deg (just north of
// east) and elevation 30.9375 deg lies at the centre of texel (column 0, row 10) of a 64 x 32
// table.
TEST(Sky, LatLongTableAgreesWithTheSunPositionFrame) {
  const SunPosition sun{90.0 - 180.0 * 10.5 / 32.0, 90.0 - 360.0 * 0.5 / 64.0};
  const auto enu = SunDirectionEnu(sun);
  const Sky sky(Eigen::Vector3d(enu[0], enu[1], enu[2]), Sky::Config{});
  EXPECT_NEAR(sky.sun_elevation_deg(), sun.elevation_deg, 1e-9);
  const std::vector<float> table = sky.BakeLatLong(64, 32);
  int brightest = -1;
  double brightest_luminance = -1.0;
  for (int texel = 0; texel < 64 * 32; ++texel) {
    const double luminance =
        Luminance({table[3 * texel], table[3 * texel + 1], table[3 * texel + 2]});
    if (luminance > brightest_luminance) {
      brightest_luminance = luminance;
      brightest = texel;
    }
  }
  EXPECT_EQ(brightest, 10 * 64 + 0);
}

TEST(Sky, NightHasAFloorAndUrbanGlowAddsToIt) {
  const Sky night(Direction(-40.0, 0.0), Sky::Config{});
  const double natural = Luminance(night.HorizontalSkyIlluminance());
  // 2e-4 cd/m^2 at the zenith, twice that at the horizon: 2 pi L (1/2 + 1/12) = 7.33e-4 lx.
  EXPECT_NEAR(natural, 2.0 * kPi * 2.0e-4 * (0.5 + 1.0 / 12.0), 2e-5);
  EXPECT_NEAR(Luminance(night.Radiance(Eigen::Vector3d::UnitZ())), 2.0e-4, 2e-6);

  Sky::Config city;
  city.urban_sky_glow_zenith_luminance_cd_m2 = 0.01;
  const Sky urban(Direction(-40.0, 0.0), city);
  const Eigen::Vector3f glow = urban.HorizontalSkyIlluminance();
  // 0.01 cd/m^2 at the zenith, 4 times that at the horizon: 2 pi L (1/2 + 3/12) = 0.047 lx.
  EXPECT_NEAR(Luminance(glow) - natural, 2.0 * kPi * 0.01 * 0.75, 1e-3);
  EXPECT_GT(glow.x(), glow.z());  // warm
  // Horizon brighter than the zenith.
  EXPECT_GT(Luminance(urban.Radiance(Direction(1.0, 0.0))),
            3.5 * Luminance(urban.Radiance(Eigen::Vector3d::UnitZ())));
}

}  // namespace
}  // namespace vtrb::sim
