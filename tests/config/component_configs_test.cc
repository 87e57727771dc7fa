// Every component Config with a Serialize visitor: an empty YAML mapping read through it gives the
// documented defaults, and a Config with every field changed survives a write-then-read round
// trip (a field the visitor forgets would come back with its default).
#include <gtest/gtest.h>

#include <string>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "localization/learned/trainer.h"
#include "localization/navigator/prior_check.h"
#include "scenes/route.h"
#include "sim/sun.h"

namespace vtrb::config {
namespace {

template <typename Config>
Config ReadText(const std::string& text) {
  Config config;
  yaml::MapReader map(YAML::Load(text), "test.yaml", "");
  Read(map, config);
  return config;
}

template <typename Config>
void ExpectDefaultsAndRoundTrip(const Config& changed) {
  EXPECT_EQ(ReadText<Config>(""), Config{});
  const std::string text = Write(changed);
  EXPECT_EQ(ReadText<Config>(text), changed) << text;
}

TEST(ComponentConfigs, Trainer) {
  const localization::learned::TrainerConfig defaults =
      ReadText<localization::learned::TrainerConfig>("");
  // As documented in localization/learned/trainer.h.
  EXPECT_EQ(defaults.width, 16);
  EXPECT_EQ(defaults.crop_width, 256);
  EXPECT_EQ(defaults.learning_rate, 1e-4);
  EXPECT_EQ(defaults.device, "auto");
  EXPECT_EQ(defaults.loss.temperature, 0.01);
  EXPECT_EQ(defaults.loss.pose_weight_y, 50.0);

  localization::learned::TrainerConfig changed;
  changed.width = 8;
  changed.input_divisor = 2;
  changed.crop_width = 128;
  changed.crop_height = 96;
  changed.independent_crops = true;
  changed.batch_size = 5;
  changed.learning_rate = 3e-5;
  changed.gradient_clip_norm = 1.5;
  changed.max_epochs = 7;
  changed.pairs_per_epoch = 100;
  changed.validation_pairs = 30;
  changed.patience_epochs = 4;
  changed.pose_loss_from_epoch = 2;
  changed.time_limit_min = 90.5;
  changed.seed = 1234567890123ULL;
  changed.device = "cpu";
  changed.threads = 2;
  changed.initial_model = "/models/a b.pt";
  changed.loss = {.temperature = 0.02,
                  .keypoint_weight = 1.0,
                  .pose_weight_x = 2.0,
                  .pose_weight_y = 40.0,
                  .pose_weight_yaw = 5.0,
                  .outlier_tolerance_m = 2.0,
                  .min_pose_inliers = 8,
                  .correspondence_weight = 0.5};
  ExpectDefaultsAndRoundTrip(changed);
}

TEST(ComponentConfigs, PriorCheck) {
  const localization::PriorCheckConfig defaults = ReadText<localization::PriorCheckConfig>("");
  // As documented in localization/navigator/prior_check.h.
  EXPECT_EQ(defaults.max_correction_m, 0.3);
  EXPECT_EQ(defaults.correction_per_vo_m, 0.05);
  EXPECT_EQ(defaults.reacquire_max_m, -1.0);
  EXPECT_EQ(defaults.heading_gain, 1.0);
  EXPECT_FALSE(defaults.planar);
  ExpectDefaultsAndRoundTrip(localization::PriorCheckConfig{.max_correction_m = 0.5,
                                                            .correction_per_vo_m = 0.1,
                                                            .max_correction_deg = 8.0,
                                                            .correction_per_vo_deg = 0.5,
                                                            .reacquire_tolerance_m = 0.2,
                                                            .reacquire_distance_m = 1.5,
                                                            .reacquire_max_m = 4.0,
                                                            .reacquire_max_deg = 20.0,
                                                            .reacquire_max_ignores_retries = true,
                                                            .planar = true,
                                                            .guided_vo_m = 2.0,
                                                            .guided_retry_vo_m = 3.0,
                                                            .guided_retry_reacquires = true,
                                                            .correction_window_m = 5.0,
                                                            .heading_gain = 0.5});
}

TEST(ComponentConfigs, RoutePart) {
  const scenes::RoutePartConfig defaults = ReadText<scenes::RoutePartConfig>("");
  EXPECT_EQ(defaults.from_m, 0.0);  // the whole route
  EXPECT_EQ(defaults.length_m, 0.0);
  ExpectDefaultsAndRoundTrip(scenes::RoutePartConfig{.from_m = 12.5, .length_m = 40.0});
}

TEST(ComponentConfigs, Place) {
  // GeoLocation has no defaults of its own: the files' default place (UTIAS) is the reader's.
  const sim::GeoLocation utias{43.7822, -79.4661, -4.0};
  sim::GeoLocation read = utias;
  yaml::MapReader empty(YAML::Load(""), "test.yaml", "");
  Read(empty, read);
  EXPECT_EQ(read, utias);
  const sim::GeoLocation changed{-33.8688, 151.2093, 10.0};
  sim::GeoLocation back = utias;
  yaml::MapReader map(YAML::Load(Write(changed)), "test.yaml", "");
  Read(map, back);
  EXPECT_EQ(back, changed);
}

}  // namespace
}  // namespace vtrb::config
