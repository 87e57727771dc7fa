#pragma once
// YAML fields that scenario and comparison files share.

#include <string>
#include <vector>

#include "config/yaml_reader.h"
#include "sim/renderer_kind.h"

namespace vtrb::scenarios {

/// Throws vtrb::FieldError naming `field` unless `text` is a local date-time "YYYY-MM-DD HH:MM"
/// (for a Config's Validate).
void CheckLocalDateTimeField(const std::string& text, const std::string& field);

/// Fails on field `key` of `map` unless `text` is a local date-time "YYYY-MM-DD HH:MM".
void CheckLocalDateTime(const yaml::MapReader& map, const std::string& key,
                        const std::string& text);

/// Reads the optional `model` field of `root` (FeatureExtractorConfig::model) into `model`: a file
/// that must exist, relative to the file that names it (made absolute), only for learned or
/// torchscript features, required by torchscript ones, and not shared by both kinds. `kinds`: the
/// feature kinds the file uses.
void ReadFeatureModel(yaml::MapReader& root, const std::vector<std::string>& kinds,
                      std::string& model);

/// Reads the optional renderer field `key` of `map` ("hdr" or "mujoco") into `kind`.
void ReadRenderer(yaml::MapReader& map, const std::string& key, sim::RendererKind& kind);

}  // namespace vtrb::scenarios
