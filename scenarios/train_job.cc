#include "scenarios/train_job.h"

#include <string>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"

namespace vtrb::scenarios {

namespace {

/// Files a chain of `base:` keys may hold, the first included: more is a cycle or a mistake.
constexpr int kMaxBaseDepth = 8;

localization::learned::TrainerConfig LoadTrainConfig(const std::filesystem::path& file, int depth) {
  localization::learned::TrainerConfig config;
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  // A base file first (relative to this one); this file's keys then replace its values.
  std::string base;
  if (root.Optional("base", base)) {
    root.Check(depth + 1 < kMaxBaseDepth, "base",
               "a chain of at most " + std::to_string(kMaxBaseDepth) + " files (no cycle)");
    std::filesystem::path base_file = base;
    if (base_file.is_relative()) base_file = std::filesystem::absolute(file).parent_path() / base;
    root.Check(std::filesystem::is_regular_file(base_file), "base",
               "a training file (relative to this one); " + base_file.string() + " is none");
    config = LoadTrainConfig(base_file.lexically_normal(), depth + 1);
  }
  const std::string inherited_model = config.initial_model;
  config::Read(root, config);
  // A relative initial model is relative to the file that names it (a base's is resolved already).
  if (config.initial_model != inherited_model && !config.initial_model.empty() &&
      std::filesystem::path(config.initial_model).is_relative()) {
    config.initial_model = (std::filesystem::absolute(file).parent_path() / config.initial_model)
                               .lexically_normal()
                               .string();
  }
  return config;
}

}  // namespace

localization::learned::TrainerConfig LoadTrainConfig(const std::filesystem::path& file) {
  return LoadTrainConfig(file, 0);
}

std::string TrainConfigYaml(const localization::learned::TrainerConfig& config) {
  return config::Write(config);
}

}  // namespace vtrb::scenarios
