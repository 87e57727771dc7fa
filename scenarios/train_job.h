#pragma once

#include <filesystem>

#include "localization/learned/trainer.h"

namespace vtrb::scenarios {

/// Reads a training YAML (`vtrbench train`): every field of localization::learned::TrainerConfig,
/// with the loss weights under `loss:`; absent fields keep their defaults, or with `base: FILE`
/// (relative to this file) the values FILE gives them, so a variant names only what it changes.
/// Throws vtrb::InputError naming the file, line and field on unknown keys, wrong types,
/// out-of-range values and a missing or cyclic base.
localization::learned::TrainerConfig LoadTrainConfig(const std::filesystem::path& file);

/// The YAML of a training configuration, as LoadTrainConfig reads it (written next to the model).
std::string TrainConfigYaml(const localization::learned::TrainerConfig& config);

}  // namespace vtrb::scenarios
