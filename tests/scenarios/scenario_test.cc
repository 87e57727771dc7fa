#include "scenarios/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "localization/navigator/localizer.h"
#include "robot/util/input_error.h"

namespace vtrb::scenarios {
namespace {

std::filesystem::path Write(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "vtrbench_tests" / "scenario";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string ErrorOf(const std::string& text) {
  try {
    LoadScenario(Write("bad_scenario.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kMinimal =
    "name: tiny\nworld: proving_ground\nteach: \"2021-08-03 12:00\"\n"
    "repeats: {datetimes: [\"2021-08-03 03:00\"]}\n";

TEST(Scenario, ShippedScenariosLoad) {
  const std::filesystem::path dir =
      std::filesystem::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "scenarios";
  const Scenario quick = LoadScenario(dir / "quickstart.yaml");
  EXPECT_EQ(quick.world, "campus");
  EXPECT_EQ(quick.repeats.size(), 5u);
  EXPECT_EQ(quick.repeats.front().label, "03:00");
  EXPECT_DOUBLE_EQ(quick.controller.max_speed_mps, 0.8);
  const Scenario smoke = LoadScenario(dir / "ci_smoke.yaml");
  EXPECT_EQ(smoke.repeats.size(), 1u);
  // The paper's experiment: the 40 repeats of the reference table, in order.
  const Scenario paper = LoadScenario(dir / "paper_lighting_change.yaml");
  EXPECT_EQ(paper.teach_datetime, "2021-08-02 12:14");
  std::ifstream table(std::filesystem::path(VTRB_TEST_DATA_DIR) /
                      "paper_lighting_change_repeats.csv");
  std::vector<std::string> expected;
  for (std::string line; std::getline(table, line);) {
    if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) continue;
    expected.push_back(line.substr(0, 10) + " " + line.substr(11, 5));
  }
  ASSERT_EQ(expected.size(), 40u);
  ASSERT_EQ(paper.repeats.size(), 40u);
  for (std::size_t i = 0; i < 40; ++i) EXPECT_EQ(paper.repeats[i].datetime, expected[i]);
}

TEST(Scenario, PublishedWeightsProfileNamesItsModelAndRefusesAMissingOne) {
  const std::filesystem::path dir =
      std::filesystem::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "scenarios";
  std::ifstream in(dir / "paper_published_weights.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  // The weights are the user's download: the shipped file names them where the README says.
  const std::string named = "model: ../networks/network_inthedark_layer32.pth";
  const std::size_t at = text.find(named);
  ASSERT_NE(at, std::string::npos);
  std::string there = text;
  const std::string weights =
      (std::filesystem::path(VTRB_TEST_DATA_DIR) / "reference_unet" / "weights.pth").string();
  there.replace(at, named.size(), "model: \"" + weights + "\"");
  const Scenario s = LoadScenario(Write("published.yaml", there));
  EXPECT_EQ(s.features, "learned");
  EXPECT_EQ(s.localization_features, "learned");
  EXPECT_EQ(s.model, weights);
  EXPECT_EQ(s.repeats.size(), 7u);
  // Written back with its model, so that the teach key sees it.
  EXPECT_EQ(LoadScenario(Write("published_again.yaml", ScenarioYaml(s))).model, weights);

  const std::string missing = ErrorOf(text);
  EXPECT_NE(missing.find("'model'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("an existing model file"), std::string::npos) << missing;
  const std::string sift = ErrorOf(std::string(kMinimal) + "model: \"" + weights + "\"\n");
  EXPECT_NE(sift.find("only with learned or torchscript features"), std::string::npos) << sift;
  const std::string torchscript = ErrorOf(std::string(kMinimal) + "features: torchscript\n");
  EXPECT_NE(torchscript.find("a TorchScript module file"), std::string::npos) << torchscript;
  const std::string both =
      ErrorOf(std::string(kMinimal) + "features: learned\nlocalization_features: torchscript\n" +
              "model: \"" + weights + "\"\n");
  EXPECT_NE(both.find("cannot share it"), std::string::npos) << both;
  // A relative model is relative to the scenario file.
  const std::filesystem::path folder = Write("relative.yaml", "").parent_path() / "relative";
  std::filesystem::create_directories(folder);
  std::filesystem::copy_file(weights, folder / "w.pth",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(folder / "relative.yaml") << kMinimal << "features: learned\nmodel: w.pth\n";
  EXPECT_EQ(LoadScenario(folder / "relative.yaml").model, (folder / "w.pth").string());
}

TEST(Scenario, RepeatRangeExpandsToTimes) {
  const Scenario s = LoadScenario(
      Write("range.yaml",
            "name: r\nworld: campus\nteach: \"2021-08-02 12:14\"\n"
            "repeats: {date: \"2021-08-03\", from: \"03:00\", to: \"22:30\", step_min: 90}\n"));
  ASSERT_EQ(s.repeats.size(), 14u);  // 03:00, 04:30, ..., 22:30
  EXPECT_EQ(s.repeats.front().datetime, "2021-08-03 03:00");
  EXPECT_EQ(s.repeats.back().datetime, "2021-08-03 22:30");
}

TEST(Scenario, EffectiveConfigReadsBackTheSame) {
  const Scenario a = LoadScenario(
      Write("a.yaml", std::string(kMinimal) +
                          "features: orb\nlocalization_features: sift\n"
                          "learned_input_divisor: 1\n"
                          "learned_keypoint_window: 8\n"
                          "learned_white_balance: true\n"
                          "localization_max_features: 4000\n"
                          "keypoints_with_depth: true\n"
                          "wheel_odometry: true\n"
                          "gyro: true\n"
                          "vo_wheel_check: true\n"
                          "vo_wheel_scale: true\n"
                          "vo_gyro_yaw: true\n"
                          "vo_thinning_keyframe_m: 0.3\n"
                          "localization_min_inliers: 25\n"
                          "corridor_m: 1.2\n"
                          "controller: {type: geometric, "
                          "lateral_gain: 2, horizon_steps: 12}\n"
                          "lighting: {fog_density_per_m: 0.02}\n"
                          "prior_check: {max_correction_m: -1, correction_per_vo_deg: 0.5, "
                          "reacquire_distance_m: 0.5, reacquire_max_m: 1, "
                          "reacquire_max_deg: 12, reacquire_max_ignores_retries: true, "
                          "planar: true, guided_vo_m: 2.5, "
                          "guided_retry_vo_m: 7, guided_retry_reacquires: true, "
                          "correction_window_m: 2, heading_gain: 0.2}\n"));
  const Scenario b = LoadScenario(Write("b.yaml", ScenarioYaml(a)));
  EXPECT_EQ(ScenarioYaml(a), ScenarioYaml(b));
  EXPECT_EQ(b.features, "orb");
  EXPECT_EQ(b.localization_features, "sift");
  EXPECT_EQ(b.learned.input_divisor, 1);
  EXPECT_EQ(b.learned.keypoint_window, 8);
  EXPECT_TRUE(b.learned.white_balance);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).learned.white_balance);
  EXPECT_EQ(b.localization_max_features, 4000);
  EXPECT_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).localization_max_features, 1000);
  EXPECT_TRUE(b.keypoints_with_depth);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).keypoints_with_depth);
  EXPECT_TRUE(b.wheel_odometry);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).wheel_odometry);
  EXPECT_TRUE(b.gyro);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).gyro);
  EXPECT_TRUE(b.vo_wheel_check);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).vo_wheel_check);
  EXPECT_TRUE(b.vo_wheel_scale);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).vo_wheel_scale);
  EXPECT_TRUE(b.vo_gyro_yaw);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).vo_gyro_yaw);
  // Every field is written, defaults too.
  const std::string minimal = ScenarioYaml(LoadScenario(Write("minimal.yaml", kMinimal)));
  EXPECT_NE(minimal.find("vo_gyro_yaw: false"), std::string::npos) << minimal;
  EXPECT_NE(minimal.find("learned_white_balance: false"), std::string::npos) << minimal;
  EXPECT_NE(minimal.find("localization_max_features: 1000"), std::string::npos) << minimal;
  EXPECT_EQ(b.vo_thinning_keyframe_m, 0.3);
  EXPECT_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).vo_thinning_keyframe_m, 0.0);
  EXPECT_EQ(b.localizer.min_inliers, 25);
  EXPECT_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).localizer.min_inliers,
            localization::Localizer::Config{}.ransac.min_inliers);
  EXPECT_DOUBLE_EQ(b.corridor_m, 1.2);
  EXPECT_EQ(b.controller.type, "geometric");
  EXPECT_DOUBLE_EQ(b.controller.geometric.lateral_gain, 2.0);
  EXPECT_EQ(b.controller.mpc.horizon_steps, 12);
  ASSERT_TRUE(b.lighting.fog_density_per_m.has_value());
  EXPECT_DOUBLE_EQ(*b.lighting.fog_density_per_m, 0.02);
  EXPECT_DOUBLE_EQ(b.prior_check.max_correction_m, -1.0);
  EXPECT_DOUBLE_EQ(b.prior_check.max_correction_deg, 5.0);
  EXPECT_DOUBLE_EQ(b.prior_check.correction_per_vo_deg, 0.5);
  EXPECT_DOUBLE_EQ(b.prior_check.reacquire_distance_m, 0.5);
  EXPECT_DOUBLE_EQ(b.prior_check.reacquire_max_m, 1.0);
  EXPECT_DOUBLE_EQ(b.prior_check.reacquire_max_deg, 12.0);
  EXPECT_TRUE(b.prior_check.reacquire_max_ignores_retries);
  EXPECT_FALSE(
      LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.reacquire_max_ignores_retries);
  EXPECT_TRUE(b.prior_check.planar);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.planar);
  EXPECT_DOUBLE_EQ(b.prior_check.guided_vo_m, 2.5);
  EXPECT_DOUBLE_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.guided_vo_m, 0.0);
  EXPECT_DOUBLE_EQ(b.prior_check.guided_retry_vo_m, 7.0);
  EXPECT_DOUBLE_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.guided_retry_vo_m,
                   0.0);
  EXPECT_TRUE(b.prior_check.guided_retry_reacquires);
  EXPECT_FALSE(LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.guided_retry_reacquires);
  EXPECT_DOUBLE_EQ(b.prior_check.correction_window_m, 2.0);
  EXPECT_DOUBLE_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.correction_window_m,
                   0.0);
  EXPECT_DOUBLE_EQ(b.prior_check.heading_gain, 0.2);
  EXPECT_DOUBLE_EQ(LoadScenario(Write("minimal.yaml", kMinimal)).prior_check.heading_gain, 1.0);
}

template <typename Config>
Config ReadText(const std::string& text) {
  Config config;
  yaml::MapReader map(YAML::Load(text), "test.yaml", "");
  config::Read(map, config);
  return config;
}

TEST(Scenario, SectionsReadTheirDefaultsFromNothingAndRoundTrip) {
  // As documented in scenarios/scenario.h.
  const SeedsConfig seeds = ReadText<SeedsConfig>("");
  EXPECT_EQ(seeds, SeedsConfig{});
  EXPECT_EQ(seeds.teach, 1u);
  EXPECT_EQ(seeds.repeats, 2u);
  const SeedsConfig seeds_changed{.teach = 7, .repeats = 1ULL << 40};
  EXPECT_EQ(ReadText<SeedsConfig>(config::Write(seeds_changed)), seeds_changed);

  const LightingConfig lighting = ReadText<LightingConfig>("");
  EXPECT_EQ(lighting, LightingConfig{});
  EXPECT_EQ(lighting.headlights, "auto");
  EXPECT_FALSE(lighting.fog_density_per_m.has_value());  // the pre-dawn fog rule
  const LightingConfig lighting_changed{.headlights = "on", .fog_density_per_m = 0.03};
  EXPECT_EQ(ReadText<LightingConfig>(config::Write(lighting_changed)), lighting_changed);

  const CameraConfig camera = ReadText<CameraConfig>("");
  EXPECT_EQ(camera, CameraConfig{});
  EXPECT_EQ(camera.renderer, sim::RendererKind::kHdr);
  EXPECT_TRUE(camera.effects);
  EXPECT_EQ(camera.noise_seed, 3u);
  const CameraConfig camera_changed{
      .renderer = sim::RendererKind::kMujoco, .effects = false, .noise_seed = 11};
  EXPECT_EQ(config::Write(camera_changed), "renderer: mujoco\neffects: false\nnoise_seed: 11\n");
  EXPECT_EQ(ReadText<CameraConfig>(config::Write(camera_changed)), camera_changed);
  EXPECT_THROW(ReadText<CameraConfig>("renderer: opengl"), InputError);

  // The whole scenario through its visitor: an empty mapping gives the defaults.
  EXPECT_EQ(config::Write(ReadText<Scenario>("")), config::Write(Scenario{}));
  const Scenario defaults;
  EXPECT_EQ(defaults.features, "orb");
  EXPECT_EQ(defaults.camera_rate_hz, 10.0);
  EXPECT_EQ(defaults.corridor_m, 1.5);
  EXPECT_EQ(defaults.localizer.min_inliers, 6);
  EXPECT_EQ(defaults.controller.max_speed_mps, 0.8);
}

TEST(Scenario, AnUnknownWorldIsAnErrorAtItsLine) {
  // Found by fuzzing the sweep loader: the message named neither the file nor the line.
  const std::string message = ErrorOf(
      "name: tiny\nworld: atlantis\nteach: \"2021-08-03 12:00\"\n"
      "repeats: {datetimes: [\"2021-08-03 03:00\", \"2021-08-03 03:00\"]}\n");
  EXPECT_NE(message.find("bad_scenario.yaml:2:8: field 'world' must be a shipped world or a world "
                         "file (unknown world 'atlantis'"),
            std::string::npos)
      << message;
  EXPECT_NE(
      ErrorOf("name: tiny\nworld: " + std::string(5000, 'w') + "\nteach: \"2021-08-03 12:00\"\n")
          .find("bad_scenario.yaml:2:8: field 'world'"),
      std::string::npos);
  // The same repeat time twice.
  EXPECT_NE(ErrorOf("name: tiny\nworld: campus\nteach: \"2021-08-03 12:00\"\n"
                    "repeats: {datetimes: [\"2021-08-03 03:00\", \"2021-08-03 03:00\"]}\n")
                .find("'repeats.datetimes' must be a list of different date-times"),
            std::string::npos);
}

TEST(Scenario, ErrorsNameFileLineColumnAndField) {
  // Unknown key, wrong type, out of range (nested), bad enumeration, bad date-time.
  std::string message = ErrorOf(std::string(kMinimal) + "speed: fast\n");
  EXPECT_NE(message.find("bad_scenario.yaml:5:1"), std::string::npos) << message;
  EXPECT_NE(message.find("'speed'"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "learned_input_divisor: 4\n");
  EXPECT_NE(message.find("bad_scenario.yaml:5:"), std::string::npos) << message;
  EXPECT_NE(message.find("learned_input_divisor"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "learned_keypoint_window: 32\n");
  EXPECT_NE(message.find("bad_scenario.yaml:5:"), std::string::npos) << message;
  EXPECT_NE(message.find("learned_keypoint_window"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "camera: {renderer: opengl}\n");
  EXPECT_NE(message.find("bad_scenario.yaml:5:"), std::string::npos) << message;
  EXPECT_NE(message.find("renderer"), std::string::npos) << message;
  EXPECT_NE(message.find("hdr or mujoco"), std::string::npos) << message;
  EXPECT_EQ(LoadScenario(Write("hdr.yaml", std::string(kMinimal) + "camera: {renderer: hdr}\n"))
                .camera.renderer,
            sim::RendererKind::kHdr);
  message = ErrorOf(std::string(kMinimal) + "localization_max_features: 0\n");
  EXPECT_NE(message.find("bad_scenario.yaml:5:"), std::string::npos) << message;
  EXPECT_NE(message.find("localization_max_features"), std::string::npos) << message;
  EXPECT_NE(message.find("1 to 10000"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {reacquire_distance_m: -1}\n");
  EXPECT_NE(message.find("reacquire_distance_m"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {reacquire_max_deg: 0}\n");
  EXPECT_NE(message.find("prior_check.reacquire_max_deg"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {guided_vo_m: -0.5}\n");
  EXPECT_NE(message.find("prior_check.guided_vo_m"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {guided_retry_vo_m: 101}\n");
  EXPECT_NE(message.find("prior_check.guided_retry_vo_m"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {correction_window_m: -1}\n");
  EXPECT_NE(message.find("prior_check.correction_window_m"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {heading_gain: 0}\n");
  EXPECT_NE(message.find("prior_check.heading_gain"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "keypoints_with_depth: maybe\n");
  EXPECT_NE(message.find("keypoints_with_depth"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "wheel_odometry: 1.5\n");
  EXPECT_NE(message.find("wheel_odometry"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "gyro: true\n");  // without wheel odometry
  EXPECT_NE(message.find("gyro"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "vo_wheel_check: true\n");
  EXPECT_NE(message.find("vo_wheel_check"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "vo_wheel_scale: true\n");  // without the wheels
  EXPECT_NE(message.find("vo_wheel_scale"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "wheel_odometry: true\nvo_gyro_yaw: true\n");
  EXPECT_NE(message.find("vo_gyro_yaw"), std::string::npos) << message;  // without the gyro
  message = ErrorOf(std::string(kMinimal) + "vo_thinning_keyframe_m: -0.1\n");
  EXPECT_NE(message.find("vo_thinning_keyframe_m"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "localization_min_inliers: 2\n");
  EXPECT_NE(message.find("localization_min_inliers"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "corridor_m: wide\n");
  EXPECT_NE(message.find("bad_scenario.yaml:5:"), std::string::npos) << message;
  EXPECT_NE(message.find("corridor_m"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "controller:\n  max_speed_mps: 9\n");
  EXPECT_NE(message.find("bad_scenario.yaml:6:"), std::string::npos) << message;
  EXPECT_NE(message.find("controller.max_speed_mps"), std::string::npos) << message;
  // A controller value the tracker's own validation rejects names the field too.
  message = ErrorOf(std::string(kMinimal) + "controller: {horizon_steps: 0}\n");
  EXPECT_NE(message.find("bad_scenario.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("horizon_steps"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "features: surf\n");
  EXPECT_NE(message.find("sift, orb, learned or torchscript"), std::string::npos) << message;
  message = ErrorOf(
      "name: x\nworld: campus\nteach: \"2021-13-03 12:00\"\n"
      "repeats: {datetimes: [\"2021-08-03 03:00\"]}\n");
  EXPECT_NE(message.find("bad_scenario.yaml:3:"), std::string::npos) << message;
  EXPECT_NE(message.find("'teach'"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "lighting: {headlights: maybe}\n");
  EXPECT_NE(message.find("lighting.headlights"), std::string::npos) << message;
  message = ErrorOf(std::string(kMinimal) + "prior_check: {max_correction_deg: 0}\n");
  EXPECT_NE(message.find("prior_check.max_correction_deg"), std::string::npos) << message;
  EXPECT_EQ(ErrorOf(kMinimal), "");
}

}  // namespace
}  // namespace vtrb::scenarios
