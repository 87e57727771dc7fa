#pragma once
// YAML fields that scenario and comparison files share.

#include <string>

#include "scenes/yaml_reader.h"
#include "sim/sun.h"

namespace vtrb::scenarios {

/// Reads the optional `place` mapping of `root` ({latitude_deg, longitude_deg, utc_offset_h}) into
/// `place`, checking the ranges.
void ReadPlace(yaml::MapReader& root, sim::GeoLocation& place);

/// Fails on field `key` of `map` unless `text` is a local date-time "YYYY-MM-DD HH:MM".
void CheckLocalDateTime(const yaml::MapReader& map, const std::string& key,
                        const std::string& text);

}  // namespace vtrb::scenarios
