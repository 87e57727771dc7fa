#include "scenarios/train_job.h"

#include <sstream>
#include <string>
#include <type_traits>

#include "robot/util/input_error.h"
#include "scenes/yaml_reader.h"

namespace vtrb::scenarios {

namespace {

/// Visits every field once, for reading (Reader = yaml::MapReader) .
template <typename Visit>
void VisitFields(localization::learned::TrainerConfig& c, Visit&& visit) {
  visit("width", c.width);
  visit("input_divisor", c.input_divisor);
  visit("crop_width", c.crop_width);
  visit("crop_height", c.crop_height);
  visit("independent_crops", c.independent_crops);
  visit("batch_size", c.batch_size);
  visit("learning_rate", c.learning_rate);
  visit("gradient_clip_norm", c.gradient_clip_norm);
  visit("max_epochs", c.max_epochs);
  visit("pairs_per_epoch", c.pairs_per_epoch);
  visit("validation_pairs", c.validation_pairs);
  visit("patience_epochs", c.patience_epochs);
  visit("pose_loss_from_epoch", c.pose_loss_from_epoch);
  visit("time_limit_min", c.time_limit_min);
  visit("seed", c.seed);
  visit("device", c.device);
  visit("threads", c.threads);
  visit("initial_model", c.initial_model);
}

template <typename Visit>
void VisitLossFields(localization::learned::LossConfig& c, Visit&& visit) {
  visit("temperature", c.temperature);
  visit("keypoint_weight", c.keypoint_weight);
  visit("pose_weight_x", c.pose_weight_x);
  visit("pose_weight_y", c.pose_weight_y);
  visit("pose_weight_yaw", c.pose_weight_yaw);
  visit("outlier_tolerance_m", c.outlier_tolerance_m);
  visit("min_pose_inliers", c.min_pose_inliers);
  visit("correspondence_weight", c.correspondence_weight);
}

}  // namespace

localization::learned::TrainerConfig LoadTrainConfig(const std::filesystem::path& file) {
  localization::learned::TrainerConfig config;
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  VisitFields(config, [&](const char* key, auto& field) { root.Optional(key, field); });
  if (root.Has("loss")) {
    yaml::MapReader loss = root.Child("loss");
    VisitLossFields(config.loss, [&](const char* key, auto& field) { loss.Optional(key, field); });
    loss.Finish();
  }
  root.Finish();
  // A relative initial model is relative to the file that names it.
  if (!config.initial_model.empty() && std::filesystem::path(config.initial_model).is_relative()) {
    config.initial_model = (std::filesystem::absolute(file).parent_path() / config.initial_model)
                               .lexically_normal()
                               .string();
  }
  try {
    localization::learned::Validate(config);
  } catch (const InputError& error) {
    throw InputError(file.string() + ": " + error.what());
  }
  return config;
}

std::string TrainConfigYaml(const localization::learned::TrainerConfig& config) {
  localization::learned::TrainerConfig copy = config;
  std::ostringstream out;
  out.precision(10);
  out << std::boolalpha;
  VisitFields(copy, [&](const char* key, const auto& field) {
    using Field = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<Field, std::string>) {
      if (field.empty()) return;  // an unset path
      // Double-quoted, so that any path reads back.
      out << key << ": \"";
      for (const char ch : field) out << (ch == '"' || ch == '\\' ? "\\" : "") << ch;
      out << "\"\n";
    } else {
      out << key << ": " << field << "\n";
    }
  });
  out << "loss:\n";
  VisitLossFields(copy.loss, [&](const char* key, const auto& field) {
    out << "  " << key << ": " << field << "\n";
  });
  return out.str();
}

}  // namespace vtrb::scenarios
