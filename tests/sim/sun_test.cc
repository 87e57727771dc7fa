#include "sim/sun.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef VTRB_TEST_DATA_DIR
#error "VTRB_TEST_DATA_DIR must be defined as a string literal naming the tests/data directory"
#endif

namespace vtrb::sim {
namespace {

constexpr double kToleranceDeg = 0.5;
constexpr int kExpectedRows = 16;

// Toronto (UTIAS) during daylight saving time.
constexpr GeoLocation kToronto{43.7822, -79.4661, -4.0};

// Smallest absolute difference between two angles in degrees, in [0, 180].
double AngleDiffDeg(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

// Splits one CSV line on commas, dropping a trailing '\r'.
std::vector<std::string> SplitCsvLine(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

TEST(SunTest, MatchesReferencePositions) {
  // Open the reference table.
  const std::string path = std::string(VTRB_TEST_DATA_DIR) + "/solar_positions.csv";
  std::ifstream file(path);
  ASSERT_TRUE(file.is_open()) << "cannot open " << path;
  std::string line;
  ASSERT_TRUE(std::getline(file, line)) << "empty file " << path;

  // Compare each row, tracking the worst errors.
  int rows = 0;
  double worst_elevation = 0.0;
  double worst_azimuth = 0.0;
  std::string worst_elevation_row;
  std::string worst_azimuth_row;
  while (std::getline(file, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.empty() || (f.size() == 1 && f[0].empty())) continue;
    ASSERT_EQ(f.size(), 7u) << "bad row: " << line;
    ++rows;
    const GeoLocation where{std::stod(f[1]), std::stod(f[2]), std::stod(f[3])};
    const SunPosition expected{std::stod(f[5]), std::stod(f[6])};
    const SunPosition got = ComputeSunPosition(where, ParseLocalDateTime(f[4]));
    const std::string row = f[0] + " " + f[4] + " (UTC" + f[3] + ")";

    const double elevation_error = std::fabs(got.elevation_deg - expected.elevation_deg);
    EXPECT_LE(elevation_error, kToleranceDeg)
        << row << ": elevation " << got.elevation_deg << " vs " << expected.elevation_deg;
    if (elevation_error > worst_elevation) {
      worst_elevation = elevation_error;
      worst_elevation_row = row;
    }

    // Azimuth is ill-conditioned with the sun near the zenith.
    EXPECT_GE(got.azimuth_deg, 0.0);
    EXPECT_LT(got.azimuth_deg, 360.0);
    if (expected.elevation_deg <= 89.0) {
      const double azimuth_error = AngleDiffDeg(got.azimuth_deg, expected.azimuth_deg);
      EXPECT_LE(azimuth_error, kToleranceDeg)
          << row << ": azimuth " << got.azimuth_deg << " vs " << expected.azimuth_deg;
      if (azimuth_error > worst_azimuth) {
        worst_azimuth = azimuth_error;
        worst_azimuth_row = row;
      }
    }
  }
  EXPECT_EQ(rows, kExpectedRows) << "unexpected row count in " << path;

  // Report the margin.
  std::printf("[   INFO   ] %d rows; worst elevation error %.4f deg (%s)\n", rows, worst_elevation,
              worst_elevation_row.c_str());
  std::printf("[   INFO   ] worst azimuth error %.4f deg (%s); tolerance %.1f deg\n", worst_azimuth,
              worst_azimuth_row.c_str(), kToleranceDeg);
}

TEST(SunTest, ParsesGoodStrings) {
  const LocalDateTime a = ParseLocalDateTime("2021-08-03 03:08");
  EXPECT_EQ(a.year, 2021);
  EXPECT_EQ(a.month, 8);
  EXPECT_EQ(a.day, 3);
  EXPECT_EQ(a.hour, 3);
  EXPECT_EQ(a.minute, 8);
  EXPECT_EQ(a.second, 0.0);

  const LocalDateTime b = ParseLocalDateTime("2024-02-29T23:59:58");
  EXPECT_EQ(b.year, 2024);
  EXPECT_EQ(b.month, 2);
  EXPECT_EQ(b.day, 29);
  EXPECT_EQ(b.hour, 23);
  EXPECT_EQ(b.minute, 59);
  EXPECT_EQ(b.second, 58.0);

  EXPECT_NO_THROW(ParseLocalDateTime("2000-02-29 00:00"));
  EXPECT_NO_THROW(ParseLocalDateTime("2021-12-31 12:30:00"));
}

TEST(SunTest, RejectsBadStringsQuotingThem) {
  for (const std::string bad :
       {"2021-13-01 10:00", "2021-02-30 10:00", "2021-08-03 25:00", "noon", "", "1900-02-29 10:00",
        "2021-08-03 10:60", "2021-08-03 10:00:60", "2021-8-3 10:00", "2021-08-03 10:00 ",
        "2021/08/03 10:00", "2021-08-03 1a:00", "2021-00-10 10:00", "2021-04-31 10:00"}) {
    try {
      ParseLocalDateTime(bad);
      ADD_FAILURE() << "no exception for \"" << bad << "\"";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("\"" + bad + "\""), std::string::npos) << message;
      EXPECT_NE(message.find("YYYY-MM-DD HH:MM"), std::string::npos) << message;
    }
  }
}

TEST(SunTest, RejectsOutOfRangeLocation) {
  const LocalDateTime when = ParseLocalDateTime("2021-08-03 12:00");
  for (const double latitude : {90.5, -91.0, std::nan("")}) {
    try {
      ComputeSunPosition({latitude, 0.0, 0.0}, when);
      ADD_FAILURE() << "no exception for latitude " << latitude;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("latitude_deg"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ComputeSunPosition({0.0, 180.5, 0.0}, when), std::invalid_argument);
  EXPECT_THROW(ComputeSunPosition({0.0, 0.0, 14.5}, when), std::invalid_argument);
  EXPECT_THROW(ComputeSunPosition({0.0, 0.0, -12.5}, when), std::invalid_argument);
  EXPECT_THROW(ComputeSunPosition(kToronto, LocalDateTime{2021, 2, 29, 12, 0}),
               std::invalid_argument);
  // The range ends themselves are allowed.
  EXPECT_NO_THROW(ComputeSunPosition({90.0, 180.0, 14.0}, when));
  EXPECT_NO_THROW(ComputeSunPosition({-90.0, -180.0, -12.0}, when));
}

TEST(SunTest, DirectionEnuAtTorontoNoonPointsSouthAndUp) {
  const SunPosition sun = ComputeSunPosition(kToronto, ParseLocalDateTime("2021-08-03 13:20"));
  const std::array<double, 3> d = SunDirectionEnu(sun);
  EXPECT_LT(d[1], 0.0);  // South of the observer.
  EXPECT_GT(d[2], 0.5);  // Well above the horizon.
  EXPECT_NEAR(std::hypot(d[0], d[1], d[2]), 1.0, 1e-12);
  EXPECT_NEAR(std::asin(d[2]) * 180.0 / std::numbers::pi, sun.elevation_deg, 1e-9);
}

TEST(SunTest, DayRolloverMatchesEquivalentUtcTime) {
  // 2021-08-03 22:30 at UTC-4 is 2021-08-04 02:30 UTC; the same instant on a UTC clock
  // (with the same longitude) must give the same sun position.
  const SunPosition local = ComputeSunPosition(kToronto, ParseLocalDateTime("2021-08-03 22:30"));
  const SunPosition utc = ComputeSunPosition({kToronto.latitude_deg, kToronto.longitude_deg, 0.0},
                                             ParseLocalDateTime("2021-08-04 02:30"));
  EXPECT_NEAR(local.elevation_deg, utc.elevation_deg, 1e-9);
  EXPECT_NEAR(AngleDiffDeg(local.azimuth_deg, utc.azimuth_deg), 0.0, 1e-9);

  // Year rollover the other way: 2022-01-01 00:30 at UTC+11 is 2021-12-31 13:30 UTC.
  const GeoLocation sydney{-33.8688, 151.2093, 11.0};
  const SunPosition a = ComputeSunPosition(sydney, ParseLocalDateTime("2022-01-01 00:30"));
  const SunPosition b = ComputeSunPosition({sydney.latitude_deg, sydney.longitude_deg, 0.0},
                                           ParseLocalDateTime("2021-12-31 13:30"));
  EXPECT_NEAR(a.elevation_deg, b.elevation_deg, 1e-9);
  EXPECT_NEAR(AngleDiffDeg(a.azimuth_deg, b.azimuth_deg), 0.0, 1e-9);
}

TEST(SunTest, PolesGiveFiniteAzimuth) {
  // At the north pole in June the sun is up all day at roughly the declination (~23.4 deg).
  for (const double latitude : {90.0, -90.0}) {
    const SunPosition sun =
        ComputeSunPosition({latitude, 0.0, 0.0}, ParseLocalDateTime("2022-06-21 12:00"));
    EXPECT_TRUE(std::isfinite(sun.azimuth_deg));
    EXPECT_GE(sun.azimuth_deg, 0.0);
    EXPECT_LT(sun.azimuth_deg, 360.0);
    EXPECT_NEAR(sun.elevation_deg, latitude > 0 ? 23.4 : -23.4, 0.1);
  }
}

}  // namespace
}  // namespace vtrb::sim
