#include "sim/sun.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vtrb::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Julian date of 1970-01-01 00:00 UTC.
constexpr double kJulianDateUnixEpoch = 2440587.5;
// Julian date of the J2000.0 epoch (2000-01-01 12:00 TT).
constexpr double kJulianDateJ2000 = 2451545.0;
constexpr double kDaysPerJulianCentury = 36525.0;
constexpr std::string_view kAllowedFormat =
    "expected \"YYYY-MM-DD HH:MM\" or \"YYYY-MM-DDTHH:MM\", optionally followed by \":SS\"";

double SinDeg(double deg) { return std::sin(deg * kDegToRad); }
double CosDeg(double deg) { return std::cos(deg * kDegToRad); }

// Wraps an angle in degrees into [0, 360).
double Wrap360(double deg) {
  double wrapped = std::fmod(deg, 360.0);
  if (wrapped < 0.0) wrapped += 360.0;
  // fmod of a tiny negative value plus 360 can round to exactly 360; also drop -0.
  if (wrapped >= 360.0) wrapped -= 360.0;
  return wrapped + 0.0;
}

bool IsLeapYear(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int DaysInMonth(int year, int month) {
  constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month == 2 && IsLeapYear(year)) return 29;
  return kDays[month - 1];
}

// Days from 1970-01-01 to the given proleptic Gregorian date (H. Hinnant's days_from_civil).
long long DaysFromCivil(int year, int month, int day) {
  // Shift the year to start in March so the leap day is the last day of the year.
  const long long y = static_cast<long long>(year) - (month <= 2 ? 1 : 0);
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const long long year_of_era = y - era * 400;  // [0, 399]
  const long long day_of_year =
      (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;  // [0, 365]
  const long long day_of_era =
      year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;
}

// Returns an empty string if the fields are in range, else a description of the first bad one.
std::string DescribeRangeError(const LocalDateTime& t) {
  if (t.month < 1 || t.month > 12) return "month must be 1-12";
  if (t.day < 1 || t.day > DaysInMonth(t.year, t.month)) {
    return "day must be 1-" + std::to_string(DaysInMonth(t.year, t.month)) + " for " +
           std::to_string(t.year) + "-" + (t.month < 10 ? "0" : "") + std::to_string(t.month);
  }
  if (t.hour < 0 || t.hour > 23) return "hour must be 0-23";
  if (t.minute < 0 || t.minute > 59) return "minute must be 0-59";
  if (!(t.second >= 0.0 && t.second < 60.0)) return "second must be in [0, 60)";
  return {};
}

// Parses exactly `width` decimal digits starting at `pos`; returns false if any is not a digit.
bool ParseDigits(std::string_view text, size_t pos, size_t width, int& value) {
  value = 0;
  for (size_t i = pos; i < pos + width; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    value = value * 10 + (text[i] - '0');
  }
  return true;
}

// Throws std::invalid_argument if `value` is not finite or outside [lo, hi].
void CheckRange(double value, double lo, double hi, const char* field, const char* unit) {
  if (value >= lo && value <= hi) return;
  throw std::invalid_argument(std::string("GeoLocation.") + field + " = " + std::to_string(value) +
                              " is out of range; allowed " + std::to_string(static_cast<int>(lo)) +
                              " to " + std::to_string(static_cast<int>(hi)) + " " + unit);
}

}  // namespace

LocalDateTime ParseLocalDateTime(std::string_view text) {
  const auto fail = [text](std::string_view why) {
    throw std::invalid_argument("invalid local date/time \"" + std::string(text) +
                                "\": " + std::string(why) + "; " + std::string(kAllowedFormat));
  };

  // Check the fixed layout: separators at fixed offsets, optional ":SS" suffix.
  const bool has_seconds = text.size() == 19;
  if (text.size() != 16 && !has_seconds) fail("wrong length");
  if (text[4] != '-' || text[7] != '-' || (text[10] != ' ' && text[10] != 'T') || text[13] != ':' ||
      (has_seconds && text[16] != ':')) {
    fail("misplaced or missing separator");
  }

  // Read the numeric fields.
  LocalDateTime t{};
  int second = 0;
  if (!ParseDigits(text, 0, 4, t.year) || !ParseDigits(text, 5, 2, t.month) ||
      !ParseDigits(text, 8, 2, t.day) || !ParseDigits(text, 11, 2, t.hour) ||
      !ParseDigits(text, 14, 2, t.minute) || (has_seconds && !ParseDigits(text, 17, 2, second))) {
    fail("fields must be zero-padded decimal digits");
  }
  t.second = second;

  // Validate the ranges (day depends on month and leap year).
  if (const std::string error = DescribeRangeError(t); !error.empty()) fail(error);
  return t;
}

SunPosition ComputeSunPosition(const GeoLocation& where, const LocalDateTime& when) {
  // Validate inputs.
  CheckRange(where.latitude_deg, -90.0, 90.0, "latitude_deg", "deg north");
  CheckRange(where.longitude_deg, -180.0, 180.0, "longitude_deg", "deg east");
  CheckRange(where.utc_offset_h, -12.0, 14.0, "utc_offset_h", "hours");
  if (const std::string error = DescribeRangeError(when); !error.empty()) {
    throw std::invalid_argument("invalid LocalDateTime: " + error);
  }

  // Julian date (UTC) of the instant. Subtracting the UTC offset from the time of day, rather
  // than from the date fields, lets the day/month/year rollover happen in the day count.
  const double local_hours = when.hour + when.minute / 60.0 + when.second / 3600.0;
  const double utc_hours = local_hours - where.utc_offset_h;
  const double julian_date = kJulianDateUnixEpoch +
                             static_cast<double>(DaysFromCivil(when.year, when.month, when.day)) +
                             utc_hours / 24.0;
  const double t = (julian_date - kJulianDateJ2000) / kDaysPerJulianCentury;  // Julian centuries.

  // Sun's mean orbital elements (degrees) and Earth's orbital eccentricity.
  const double mean_longitude = Wrap360(280.46646 + t * (36000.76983 + t * 0.0003032));
  const double mean_anomaly = 357.52911 + t * (35999.05029 - 0.0001537 * t);
  const double eccentricity = 0.016708634 - t * (0.000042037 + 0.0000001267 * t);

  // Equation of centre, true longitude, and apparent longitude (nutation and aberration).
  const double centre = SinDeg(mean_anomaly) * (1.914602 - t * (0.004817 + 0.000014 * t)) +
                        SinDeg(2.0 * mean_anomaly) * (0.019993 - 0.000101 * t) +
                        SinDeg(3.0 * mean_anomaly) * 0.000289;
  const double true_longitude = mean_longitude + centre;
  const double omega = 125.04 - 1934.136 * t;  // Longitude of the Moon's ascending node.
  const double apparent_longitude = true_longitude - 0.00569 - 0.00478 * SinDeg(omega);

  // Obliquity of the ecliptic (mean, then corrected for nutation), and declination.
  const double mean_obliquity =
      23.0 + (26.0 + (21.448 - t * (46.815 + t * (0.00059 - t * 0.001813))) / 60.0) / 60.0;
  const double obliquity = mean_obliquity + 0.00256 * CosDeg(omega);
  const double declination = std::asin(SinDeg(obliquity) * SinDeg(apparent_longitude)) * kRadToDeg;

  // Equation of time in minutes (apparent minus mean solar time).
  const double y = std::pow(std::tan(obliquity * kDegToRad / 2.0), 2);
  const double l0 = mean_longitude * kDegToRad;
  const double m = mean_anomaly * kDegToRad;
  const double e = eccentricity;
  const double equation_of_time_min =
      4.0 * kRadToDeg *
      (y * std::sin(2.0 * l0) - 2.0 * e * std::sin(m) +
       4.0 * e * y * std::sin(m) * std::cos(2.0 * l0) - 0.5 * y * y * std::sin(4.0 * l0) -
       1.25 * e * e * std::sin(2.0 * m));

  // True solar time at the observer's longitude, then the hour angle (0 at solar noon,
  // positive in the afternoon), in degrees.
  const double true_solar_time_min =
      utc_hours * 60.0 + equation_of_time_min + 4.0 * where.longitude_deg;
  const double hour_angle = true_solar_time_min / 4.0 - 180.0;

  // Sun direction in East-North-Up components. Using atan2 on these keeps the azimuth well
  // defined near the zenith and at the poles (where an acos-based azimuth divides by ~0).
  const double sin_lat = SinDeg(where.latitude_deg);
  const double cos_lat = CosDeg(where.latitude_deg);
  const double sin_dec = SinDeg(declination);
  const double cos_dec = CosDeg(declination);
  const double east = -cos_dec * SinDeg(hour_angle);
  const double north = sin_dec * cos_lat - cos_dec * sin_lat * CosDeg(hour_angle);
  const double up = sin_dec * sin_lat + cos_dec * cos_lat * CosDeg(hour_angle);

  // Convert to elevation and compass azimuth.
  SunPosition sun;
  sun.elevation_deg = std::atan2(up, std::hypot(east, north)) * kRadToDeg;
  sun.azimuth_deg = Wrap360(std::atan2(east, north) * kRadToDeg);
  return sun;
}

std::array<double, 3> SunDirectionEnu(const SunPosition& sun) {
  // Spherical to Cartesian: azimuth is measured from north (+y) towards east (+x).
  const double cos_el = CosDeg(sun.elevation_deg);
  return {cos_el * SinDeg(sun.azimuth_deg), cos_el * CosDeg(sun.azimuth_deg),
          SinDeg(sun.elevation_deg)};
}

}  // namespace vtrb::sim
