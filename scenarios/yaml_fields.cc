#include "scenarios/yaml_fields.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "localization/features/extractor_factory.h"
#include "robot/util/name_value.h"
#include "sim/sun.h"

namespace vtrb::scenarios {

void CheckLocalDateTimeField(const std::string& text, const std::string& field) {
  try {
    sim::ParseLocalDateTime(text);
  } catch (const std::invalid_argument&) {
    throw FieldError(field, "a local date-time \"YYYY-MM-DD HH:MM\"");
  }
}

void CheckLocalDateTime(const yaml::MapReader& map, const std::string& key,
                        const std::string& text) {
  try {
    CheckLocalDateTimeField(text, key);
  } catch (const FieldError& e) {
    map.Check(false, e.field(), e.allowed());
  }
}

void ReadFeatureModel(yaml::MapReader& root, const std::vector<std::string>& kinds,
                      std::string& model) {
  const auto uses = [&](const char* kind) { return std::ranges::count(kinds, kind) > 0; };
  root.Optional("model", model);
  if (uses("torchscript")) {
    root.Check(!model.empty(), "model", "a TorchScript module file for torchscript features");
    root.Check(!uses("learned"), "model",
               "one file, so learned and torchscript features cannot share it: use one kind");
  }
  if (model.empty()) return;
  root.Check(uses("learned") || uses("torchscript"), "model",
             "set only with learned or torchscript features");
  // Relative to the file that names it, as a train file's initial_model.
  if (std::filesystem::path(model).is_relative()) {
    model = (std::filesystem::absolute(root.file()).parent_path() / model).lexically_normal();
  }
  root.Check(std::filesystem::is_regular_file(model), "model", "an existing model file");
}

void ReadRenderer(yaml::MapReader& map, const std::string& key, sim::RendererKind& kind) {
  std::string name;
  if (map.Optional(key, name)) {
    map.Check(sim::EnumFromName(name, kind), key, std::string(sim::EnumNames(kind)));
  }
}

}  // namespace vtrb::scenarios
