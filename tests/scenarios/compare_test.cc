#include "scenarios/compare.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/yaml_archive.h"
#include "config/yaml_reader.h"
#include "robot/util/input_error.h"
#include "tests/fresh_dir.h"
#include "tests/scenarios/shell.h"

namespace vtrb::scenarios {
namespace {

std::filesystem::path TestDir(const std::string& name) {
  return vtrb::testing::FreshDir("compare_" + name);
}

TEST(Compare, NoonMapLocalizesNoonEverywhereAndNightWorse) {
  // 8 m of the proving ground, ORB, taught at noon, repeated at noon and at night.
  const auto dir = TestDir("noon_night");
  std::ofstream(dir / "tiny.yaml")
      << "name: tiny\nworld: proving_ground\nteach: [\"12:00\"]\nrepeat: [\"12:00\", \"03:00\"]\n"
         "features: [orb]\nroute: {from_m: 2, length_m: 8}\nkeyframe_spacing_m: 0.5\n";
  const Comparison comparison = LoadComparison(dir / "tiny.yaml");
  const auto result = RunComparison(comparison, dir / "out", {});
  std::ifstream in(dir / "out" / "compare.json");
  EXPECT_EQ(nlohmann::json::parse(in), result);
  EXPECT_EQ(result.at("scene"), "proving_ground");
  EXPECT_EQ(result.at("format_version"), 1);
  EXPECT_TRUE(result.at("vtrbench_version").is_string());
  const auto& orb = result.at("features").at("orb");
  EXPECT_EQ(orb.at("teach"), nlohmann::json({"12:00"}));
  EXPECT_EQ(orb.at("repeat"), nlohmann::json({"12:00", "03:00"}));
  EXPECT_GE(orb.at("keyframes")[0][0].get<int>(), 14);  // 8 m every 0.5 m
  // Same light: every keyframe localizes with many inliers. Night: far fewer.
  EXPECT_DOUBLE_EQ(orb.at("success_rate")[0][0].get<double>(), 1.0);
  const double noon = orb.at("median_inliers")[0][0].get<double>();
  const double night = orb.at("median_inliers")[0][1].get<double>();
  EXPECT_GT(noon, 50.0);
  EXPECT_LT(night, 0.5 * noon);
  EXPECT_DOUBLE_EQ(orb.at("matcher").at("ratio").get<double>(), 0.8);
  // At noon the localizations are right: none is 0.5 m or 5 deg off the ground truth.
  EXPECT_DOUBLE_EQ(orb.at("wrong_pose_rate")[0][0].get<double>(), 0.0);
  // At night, the rate is the share of the repeat's keyframes whose pose is wrong, as
  // keyframes.csv gives them one by one.
  std::ifstream rows(dir / "out" / "keyframes.csv");
  std::string row;
  std::getline(rows, row);  // the header
  int night_keyframes = 0;
  int night_wrong = 0;
  while (std::getline(rows, row)) {
    const std::vector<std::string> fields = vtrb::testing::CsvFields(row);
    if (fields.at(2) != "03:00") continue;
    ++night_keyframes;
    if (fields.at(6) == "1" && (std::stod(fields.at(7)) > 0.5 || std::stod(fields.at(8)) > 5.0)) {
      ++night_wrong;
    }
  }
  ASSERT_EQ(night_keyframes, orb.at("keyframes")[0][1].get<int>());
  EXPECT_DOUBLE_EQ(orb.at("wrong_pose_rate")[0][1].get<double>(),
                   double(night_wrong) / night_keyframes);
  // The median position error at noon is centimetres, well below the median distance to the
  // nearest taught vertex (what a "no motion from the nearest vertex" answer would be off by).
  const double offset = result.at("median_nearest_vertex_m")[0][0].get<double>();
  EXPECT_GT(offset, 0.0);
  EXPECT_LE(offset, 0.5);  // keyframes every 0.5 m
  EXPECT_LT(orb.at("median_error_m")[0][0].get<double>(), 0.03);
  EXPECT_TRUE(orb.at("joint_window").get<bool>());
  EXPECT_TRUE(orb.at("refine_matches").get<bool>());
  EXPECT_DOUBLE_EQ(orb.at("rematch_radius_px").get<double>(), 0.0);
  EXPECT_EQ(orb.at("max_features").get<int>(), 1000);
  // No keyframe keeps more than the budget.
  EXPECT_LE(orb.at("median_live_features")[0].get<double>(), 1000.0);
  // keyframes.csv: a row per repeat keyframe, every noon one localized.
  std::ifstream csv(dir / "out" / "keyframes.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "features,teach,repeat,keyframe,matches,inliers,success,error_m,error_deg");
  int noon_rows = 0;
  int night_rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> fields = vtrb::testing::CsvFields(line);
    if (line.rfind("orb,12:00,12:00,", 0) == 0) {
      ASSERT_EQ(fields.size(), 9u) << line;
      EXPECT_EQ(fields[6], "1") << line;
      EXPECT_LT(std::stod(fields[7]), 0.1) << line;
      ++noon_rows;
    } else if (line.rfind("orb,12:00,03:00,", 0) == 0) {
      ++night_rows;
    } else {
      ADD_FAILURE() << line;
    }
  }
  EXPECT_EQ(noon_rows, orb.at("keyframes")[0][0].get<int>());
  EXPECT_EQ(night_rows, orb.at("keyframes")[0][1].get<int>());
}

TEST(Compare, TwiceGivesTheSameFiles) {
  const auto dir = TestDir("twice");
  std::ofstream(dir / "tiny.yaml")
      << "name: tiny\nworld: proving_ground\nteach: [\"12:00\"]\nrepeat: [\"03:00\"]\n"
         "features: [orb, sift]\nroute: {from_m: 2, length_m: 4}\nkeyframe_spacing_m: 0.5\n";
  const Comparison comparison = LoadComparison(dir / "tiny.yaml");
  RunComparison(comparison, dir / "a", {});
  RunComparison(comparison, dir / "b", {});
  const std::string first = vtrb::testing::ReadFile(dir / "a" / "compare.json");
  EXPECT_GT(first.size(), 100u);
  EXPECT_EQ(first, vtrb::testing::ReadFile(dir / "b" / "compare.json"));
  EXPECT_EQ(vtrb::testing::ReadFile(dir / "a" / "keyframes.csv"),
            vtrb::testing::ReadFile(dir / "b" / "keyframes.csv"));
}

TEST(Compare, RefinedLearnedMatchesMeasureThePoseAtNoon) {
  // 8 m of the proving ground (unseen in training), the shipped learned model, noon on noon.
  const auto dir = TestDir("learned_refined");
  const std::string file =
      "name: learned\nworld: proving_ground\nteach: [\"12:00\"]\nrepeat: [\"12:00\"]\n"
      "features: [learned]\nroute: {from_m: 2, length_m: 8}\nkeyframe_spacing_m: 0.5\n";
  std::ofstream(dir / "refined.yaml") << file;
  std::ofstream(dir / "unrefined.yaml") << file << "refine_matches: false\n";
  const auto refined = RunComparison(LoadComparison(dir / "refined.yaml"), dir / "on", {});
  const auto unrefined = RunComparison(LoadComparison(dir / "unrefined.yaml"), dir / "off", {});
  const auto& on = refined.at("features").at("learned");
  const auto& off = unrefined.at("features").at("learned");
  EXPECT_TRUE(on.at("refine_matches").get<bool>());
  EXPECT_FALSE(off.at("refine_matches").get<bool>());
  EXPECT_DOUBLE_EQ(on.at("success_rate")[0][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(on.at("wrong_pose_rate")[0][0].get<double>(), 0.0);
  // Unrefined, the error is about the distance to the nearest taught vertex (same-pixel matches:
  // "no motion from that vertex"); refined, well below it (measured: 0.035 m, 0.080 m unrefined,
  // 0.078 m to the nearest vertex).
  const double nearest = refined.at("median_nearest_vertex_m")[0][0].get<double>();
  const double error_on = on.at("median_error_m")[0][0].get<double>();
  const double error_off = off.at("median_error_m")[0][0].get<double>();
  EXPECT_GT(nearest, 0.04);
  EXPECT_LT(error_on, 0.05);
  EXPECT_LT(error_on, 0.7 * error_off);
}

TEST(Compare, MatcherSettingsAreReadAndChecked) {
  const auto dir = TestDir("matcher");
  const std::string head = "name: m\nworld: campus\nteach: [\"12:00\"]\nrepeat: [\"13:00\"]\n";
  std::ofstream(dir / "default.yaml") << head;
  EXPECT_FALSE(LoadComparison(dir / "default.yaml").localizer.matcher_ratio.has_value());
  std::ofstream(dir / "set.yaml") << head << "matcher_ratio: 0.9\nmatcher_mutual: false\n";
  const Comparison set = LoadComparison(dir / "set.yaml");
  EXPECT_DOUBLE_EQ(set.localizer.matcher_ratio.value_or(0.0), 0.9);
  EXPECT_FALSE(set.localizer.matcher_mutual);
  EXPECT_TRUE(set.localizer.joint_window);
  std::ofstream(dir / "per_vertex.yaml") << head << "joint_window: false\n";
  EXPECT_FALSE(LoadComparison(dir / "per_vertex.yaml").localizer.joint_window);
  EXPECT_TRUE(set.localizer.refine_matches);
  std::ofstream(dir / "unrefined.yaml") << head << "refine_matches: false\n";
  EXPECT_FALSE(LoadComparison(dir / "unrefined.yaml").localizer.refine_matches);
  EXPECT_EQ(set.learned.input_divisor, 0);
  std::ofstream(dir / "full_size.yaml") << head << "learned_input_divisor: 1\n";
  EXPECT_EQ(LoadComparison(dir / "full_size.yaml").learned.input_divisor, 1);
  std::ofstream(dir / "bad_divisor.yaml") << head << "learned_input_divisor: 3\n";
  EXPECT_THROW(LoadComparison(dir / "bad_divisor.yaml"), InputError);
  EXPECT_EQ(set.learned.keypoint_window, 16);
  std::ofstream(dir / "window.yaml") << head << "learned_keypoint_window: 8\n";
  EXPECT_EQ(LoadComparison(dir / "window.yaml").learned.keypoint_window, 8);
  std::ofstream(dir / "bad_window.yaml") << head << "learned_keypoint_window: 12\n";
  EXPECT_THROW(LoadComparison(dir / "bad_window.yaml"), InputError);
  EXPECT_FALSE(set.learned.white_balance);
  std::ofstream(dir / "balanced.yaml") << head << "learned_white_balance: true\n";
  EXPECT_TRUE(LoadComparison(dir / "balanced.yaml").learned.white_balance);
  std::ofstream(dir / "bad_balance.yaml") << head << "learned_white_balance: grey\n";
  EXPECT_THROW(LoadComparison(dir / "bad_balance.yaml"), InputError);
  EXPECT_FALSE(set.keypoints_with_depth);
  std::ofstream(dir / "with_depth.yaml") << head << "keypoints_with_depth: true\n";
  EXPECT_TRUE(LoadComparison(dir / "with_depth.yaml").keypoints_with_depth);
  std::ofstream(dir / "bad_depth.yaml") << head << "keypoints_with_depth: sometimes\n";
  EXPECT_THROW(LoadComparison(dir / "bad_depth.yaml"), InputError);
  EXPECT_EQ(set.localizer.rematch_radius_px, 0.0);
  std::ofstream(dir / "rematch.yaml") << head << "rematch_radius_px: 20\n";
  EXPECT_EQ(LoadComparison(dir / "rematch.yaml").localizer.rematch_radius_px, 20.0);
  std::ofstream(dir / "bad_rematch.yaml") << head << "rematch_radius_px: -5\n";
  EXPECT_THROW(LoadComparison(dir / "bad_rematch.yaml"), InputError);
  EXPECT_EQ(set.max_features, 1000);
  std::ofstream(dir / "budget.yaml") << head << "max_features: 2000\n";
  EXPECT_EQ(LoadComparison(dir / "budget.yaml").max_features, 2000);
  std::ofstream(dir / "bad_budget.yaml") << head << "max_features: 0\n";
  EXPECT_THROW(LoadComparison(dir / "bad_budget.yaml"), InputError);
  std::ofstream(dir / "bad.yaml") << head << "matcher_ratio: 1.5\n";
  try {
    LoadComparison(dir / "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("matcher_ratio"), std::string::npos) << e.what();
  }
}

std::filesystem::path ShippedScenarios() {
  return std::filesystem::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "scenarios";
}

TEST(Compare, ShippedCampusComparisonLoads) {
  const Comparison c = LoadComparison(ShippedScenarios() / "compare_campus.yaml");
  EXPECT_EQ(c.world, "campus");
  EXPECT_EQ(c.teach, std::vector<std::string>({"12:00"}));
  EXPECT_EQ(c.repeat, std::vector<std::string>(
                          {"03:00", "05:50", "07:16", "12:00", "16:00", "19:57", "22:00"}));
  EXPECT_EQ(c.features, std::vector<std::string>({"sift", "orb", "learned"}));
  EXPECT_EQ(c.learned.input_divisor, 1);
  EXPECT_EQ(c.learned.keypoint_window, 4);
  EXPECT_TRUE(c.keypoints_with_depth);
  EXPECT_TRUE(LoadComparison(ShippedScenarios() / "compare_quick.yaml").keypoints_with_depth);
}

/// Expects `dense` to be `base` with 2x2 keypoint windows, a budget of 4000 and SIFT and the
/// learned features only: the same world, route, keyframes and settings otherwise.
void ExpectDenseVersionOf(const Comparison& base, const Comparison& dense) {
  EXPECT_EQ(dense.world, base.world);
  EXPECT_EQ(dense.place.latitude_deg, base.place.latitude_deg);
  EXPECT_EQ(dense.place.longitude_deg, base.place.longitude_deg);
  EXPECT_EQ(dense.place.utc_offset_h, base.place.utc_offset_h);
  EXPECT_EQ(dense.date, base.date);
  EXPECT_EQ(dense.teach, base.teach);
  EXPECT_EQ(dense.seed, base.seed);
  EXPECT_EQ(dense.route, base.route);
  EXPECT_EQ(dense.keyframe_spacing_m, base.keyframe_spacing_m);
  EXPECT_EQ(dense.learned.input_divisor, base.learned.input_divisor);
  EXPECT_EQ(dense.keypoints_with_depth, base.keypoints_with_depth);
  EXPECT_EQ(dense.speed_mps, base.speed_mps);
  EXPECT_EQ(dense.localizer, base.localizer);
  EXPECT_EQ(dense.learned.white_balance, base.learned.white_balance);
  EXPECT_EQ(base.learned.keypoint_window, 4);
  EXPECT_EQ(dense.learned.keypoint_window, 2);
  EXPECT_EQ(base.max_features, 1000);
  EXPECT_EQ(dense.max_features, 4000);
  EXPECT_EQ(dense.features, std::vector<std::string>({"sift", "learned"}));
}

TEST(Compare, ShippedDenseComparisonIsTheQuickOneWithFinerWindowsAndABudget) {
  const Comparison quick = LoadComparison(ShippedScenarios() / "compare_quick.yaml");
  const Comparison dense =
      LoadComparison(ShippedScenarios() / "studies/learned_dense_keypoints/compare.yaml");
  ExpectDenseVersionOf(quick, dense);
  // The same drives: they are seeded by their place in the lists.
  EXPECT_EQ(dense.repeat, quick.repeat);
}

TEST(Compare, ShippedWholeLoopDenseComparisonIsTheCampusOneAtNightAndLowSun) {
  const Comparison campus = LoadComparison(ShippedScenarios() / "compare_campus.yaml");
  const Comparison dense =
      LoadComparison(ShippedScenarios() / "studies/compare_campus_dense/compare.yaml");
  ExpectDenseVersionOf(campus, dense);
  // Night and the low sun only; the night drive is the first in both lists, so the same drive.
  EXPECT_EQ(dense.repeat, std::vector<std::string>({"03:00", "07:16"}));
  EXPECT_EQ(dense.repeat.front(), campus.repeat.front());
}

TEST(Compare, ShippedWholeLoopDenseComparisonAt2200IsTheCampusOneAtThatTimeAlone) {
  const Comparison campus = LoadComparison(ShippedScenarios() / "compare_campus.yaml");
  const Comparison dense =
      LoadComparison(ShippedScenarios() / "studies/compare_campus_dense/compare_2200.yaml");
  ExpectDenseVersionOf(campus, dense);
  EXPECT_EQ(dense.repeat, std::vector<std::string>({"22:00"}));
  EXPECT_EQ(campus.repeat.back(), "22:00");
}

TEST(Compare, ReadsItsDefaultsFromNothingAndRoundTrips) {
  const auto read = [](const std::string& text) {
    Comparison c;
    yaml::MapReader map(YAML::Load(text), "test.yaml", "");
    config::Read(map, c);
    return c;
  };
  // As documented in scenarios/compare.h.
  const Comparison defaults = read("");
  EXPECT_EQ(defaults, Comparison{});
  EXPECT_EQ(defaults.world, "campus");
  EXPECT_EQ(defaults.features, (std::vector<std::string>{"sift", "orb"}));
  EXPECT_EQ(defaults.keyframe_spacing_m, 0.3);
  EXPECT_EQ(defaults.localizer, localization::LocalizerSettings{});
  Comparison changed;
  changed.name = "changed";
  changed.world = "field";
  changed.place = {-33.8688, 151.2093, 10.0};
  changed.date = "2021-12-21";
  changed.teach = {"06:00", "12:00"};
  changed.repeat = {"03:00", "22:00"};
  changed.features = {"learned"};
  changed.route = {.from_m = 5.0, .length_m = 40.0};
  changed.keyframe_spacing_m = 0.5;
  changed.speed_mps = 1.0;
  changed.localizer = {.matcher_ratio = 0.9, .joint_window = false, .min_inliers = 10};
  changed.model = "/models/m.pt";
  changed.learned = {.input_divisor = 1, .keypoint_window = 4, .white_balance = true};
  changed.keypoints_with_depth = true;
  changed.renderer = sim::RendererKind::kMujoco;
  changed.max_features = 2000;
  changed.seed = 99;
  const std::string text = config::Write(changed);
  EXPECT_EQ(read(text), changed) << text;
  EXPECT_THROW(read("teach: [\"12:00\", \"7:00\"]"), InputError);
}

TEST(Compare, BadFileNamesLineAndField) {
  const auto dir = TestDir("bad");
  std::ofstream(dir / "bad.yaml") << "name: bad\nworld: campus\nteach: [\"12:00\"]\n"
                                     "repeat: [\"25:00\"]\n";
  try {
    LoadComparison(dir / "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.yaml:4:"), std::string::npos) << message;
    EXPECT_NE(message.find("'repeat'"), std::string::npos) << message;
  }
  std::ofstream(dir / "bad2.yaml") << "name: bad\nworld: campus\nteach: [\"12:00\"]\n"
                                      "repeat: [\"13:00\"]\nfeatures: [surf]\n";
  EXPECT_THROW(LoadComparison(dir / "bad2.yaml"), InputError);
}

}  // namespace
}  // namespace vtrb::scenarios
