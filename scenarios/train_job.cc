#include "scenarios/train_job.h"

#include <string>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"

namespace vtrb::scenarios {

localization::learned::TrainerConfig LoadTrainConfig(const std::filesystem::path& file) {
  localization::learned::TrainerConfig config;
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  config::Read(root, config);
  // A relative initial model is relative to the file that names it.
  if (!config.initial_model.empty() && std::filesystem::path(config.initial_model).is_relative()) {
    config.initial_model = (std::filesystem::absolute(file).parent_path() / config.initial_model)
                               .lexically_normal()
                               .string();
  }
  return config;
}

std::string TrainConfigYaml(const localization::learned::TrainerConfig& config) {
  return config::Write(config);
}

}  // namespace vtrb::scenarios
