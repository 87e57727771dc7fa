// Solar position model: where the sun is in the sky for a place on Earth and a local clock time.
//
// Uses the NOAA solar calculator formulation (Julian-day based, after Meeus), giving the
// geometric position of the sun's centre without atmospheric refraction. Accurate to a few
// hundredths of a degree for years 1950-2100.

#pragma once

#include <array>
#include <string_view>

#include "robot/util/name_value.h"

namespace vtrb::sim {

/// A calendar date (proleptic Gregorian) and local clock time at a place. The clock is the one
/// described by GeoLocation::utc_offset_h (e.g. local daylight time), not UTC.
struct LocalDateTime {
  int year;             ///< Calendar year, e.g. 2021.
  int month;            ///< 1-12.
  int day;              ///< 1-31, valid for the month (leap years included).
  int hour;             ///< 0-23.
  int minute;           ///< 0-59.
  double second = 0.0;  ///< [0, 60).
};

/// Parses "YYYY-MM-DD HH:MM" or "YYYY-MM-DDTHH:MM", optionally followed by ":SS" (whole seconds).
/// Field widths are fixed (zero-padded) and no surrounding whitespace is accepted. Throws
/// std::invalid_argument, quoting the text and stating the allowed format, when the text does not
/// match or a field is out of range (month 1-12, day valid for the month, hour 0-23, minute and
/// second 0-59).
LocalDateTime ParseLocalDateTime(std::string_view text);

/// Where on Earth the observer is, and which local clock their times are read from.
struct GeoLocation {
  double latitude_deg;   ///< Geodetic latitude, degrees north, [-90, 90].
  double longitude_deg;  ///< Longitude, degrees east, [-180, 180].
  double utc_offset_h;   ///< Local clock minus UTC, hours, [-12, 14] (e.g. -4 for EDT).

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(latitude_deg));
    a->Visit(VTRB_NVP(longitude_deg));
    a->Visit(VTRB_NVP(utc_offset_h));
  }
  /// Throws vtrb::FieldError naming the field out of its range.
  void Validate() const {
    CheckField(latitude_deg >= -90 && latitude_deg <= 90, "latitude_deg", "in [-90, 90] degrees");
    CheckField(longitude_deg >= -180 && longitude_deg <= 180, "longitude_deg",
               "in [-180, 180] degrees");
    CheckField(utc_offset_h >= -12 && utc_offset_h <= 14, "utc_offset_h", "in [-12, 14] hours");
  }
  bool operator==(const GeoLocation&) const = default;
};

/// Sun position in the observer's local horizontal frame.
struct SunPosition {
  double elevation_deg;  ///< Angle of the sun's centre above the horizon, degrees; negative below.
  double azimuth_deg;    ///< Compass bearing of the sun, degrees clockwise from north, [0, 360).
};

/// Computes the geometric (unrefracted) sun position seen from `where` at local time `when`.
/// Throws std::invalid_argument naming the field and its allowed range if a GeoLocation field is
/// out of range (or not finite), or if a LocalDateTime field is out of range.
SunPosition ComputeSunPosition(const GeoLocation& where, const LocalDateTime& when);

/// Unit vector from the ground towards the sun in the observer's East-North-Up frame
/// (x east, y north, z up), built from elevation and azimuth.
std::array<double, 3> SunDirectionEnu(const SunPosition& sun);

}  // namespace vtrb::sim
