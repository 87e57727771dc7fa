// Every component Config with a Serialize visitor (the scenario's own sections: scenarios/
// scenario_test.cc): an empty YAML mapping read through it gives the
// documented defaults, and a Config with every field changed survives a write-then-read round
// trip (a field the visitor forgets would come back with its default).
#include <gtest/gtest.h>

#include <string>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "controller/tracker_factory.h"
#include "localization/features/learned_options.h"
#include "localization/learned/trainer.h"
#include "localization/navigator/localizer.h"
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

TEST(ComponentConfigs, Tracker) {
  const controller::TrackerConfig defaults = ReadText<controller::TrackerConfig>("");
  // As documented in controller/tracker_factory.h, mpc_tracker.h and path_tracker.h.
  EXPECT_EQ(defaults.type, "mpc");
  EXPECT_EQ(defaults.max_speed_mps, 0.8);
  EXPECT_EQ(defaults.mpc.horizon_steps, 9);
  EXPECT_EQ(defaults.mpc.step_s, 0.15);
  controller::TrackerConfig changed;
  changed.type = "geometric";
  changed.max_speed_mps = 0.5;
  changed.geometric.lateral_gain = 2.5;
  changed.geometric.heading_gain = 1.5;
  changed.geometric.max_yaw_rate_radps = 0.7;
  changed.mpc.lateral_weight = 30.0;
  changed.mpc.heading_weight = 6.0;
  changed.mpc.horizon_steps = 12;
  changed.mpc.step_s = 0.2;
  changed.mpc.max_angular_radps = 1.5;
  changed.mpc.max_linear_accel_mps2 = 0.7;
  changed.mpc.max_angular_accel_radps2 = 3.0;
  ExpectDefaultsAndRoundTrip(changed);
}

TEST(ComponentConfigs, LearnedOptions) {
  // Keys of the holder's mapping, prefixed: learned_input_divisor and so on.
  const localization::LearnedOptions defaults = ReadText<localization::LearnedOptions>("");
  EXPECT_EQ(defaults.input_divisor, 0);  // the model's own
  EXPECT_EQ(defaults.keypoint_window, 16);
  EXPECT_FALSE(defaults.white_balance);
  ExpectDefaultsAndRoundTrip(localization::LearnedOptions{
      .input_divisor = 2, .keypoint_window = 4, .white_balance = true});
  EXPECT_NE(Write(defaults).find("learned_keypoint_window: 16"), std::string::npos);
  EXPECT_THROW(ReadText<localization::LearnedOptions>("learned_keypoint_window: 3"), InputError);
}

TEST(ComponentConfigs, LocalizerSettings) {
  const localization::LocalizerSettings defaults = ReadText<localization::LocalizerSettings>("");
  // As documented in localization/navigator/localizer_settings.h: Localizer::Config's defaults.
  EXPECT_FALSE(defaults.matcher_ratio.has_value());
  EXPECT_TRUE(defaults.matcher_mutual);
  EXPECT_TRUE(defaults.joint_window);
  EXPECT_TRUE(defaults.refine_matches);
  EXPECT_EQ(defaults.rematch_radius_px, 0.0);
  EXPECT_EQ(defaults.min_inliers, 6);
  ExpectDefaultsAndRoundTrip(localization::LocalizerSettings{.matcher_ratio = 0.7,
                                                             .matcher_mutual = false,
                                                             .joint_window = false,
                                                             .refine_matches = false,
                                                             .rematch_radius_px = 20.0,
                                                             .min_inliers = 25});

  // The localizer's config of the defaults is Localizer::Config's, with each kind's matcher.
  for (const char* kind : {"sift", "orb", "learned"}) {
    const localization::Localizer::Config config = LocalizerConfigFor(defaults, kind);
    const localization::Localizer::Config plain;
    EXPECT_EQ(config.matcher.ratio, localization::MatcherConfigFor(kind).ratio) << kind;
    EXPECT_EQ(config.matcher.mutual, plain.matcher.mutual);
    EXPECT_EQ(config.joint_window, plain.joint_window);
    EXPECT_EQ(config.refinement.radius_px, plain.refinement.radius_px);
    EXPECT_EQ(config.rematch_radius_px, plain.rematch_radius_px);
    EXPECT_EQ(config.ransac.min_inliers, plain.ransac.min_inliers);
  }
  const localization::LocalizerSettings set{
      .matcher_ratio = 0.7, .refine_matches = false, .rematch_radius_px = 20.0, .min_inliers = 25};
  const localization::Localizer::Config config = LocalizerConfigFor(set, "learned");
  EXPECT_EQ(config.matcher.ratio, 0.7);
  EXPECT_EQ(config.refinement.radius_px, 0.0);
  EXPECT_EQ(config.rematch_radius_px, 20.0);
  EXPECT_EQ(config.ransac.min_inliers, 25);
  EXPECT_THROW(ReadText<localization::LocalizerSettings>("localization_min_inliers: 2"),
               InputError);
  EXPECT_THROW(ReadText<localization::LocalizerSettings>("matcher_ratio: 1.5"), InputError);
}

}  // namespace
}  // namespace vtrb::config
