#include "scenarios/dataset.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "localization/learned/dataset.h"
#include "localization/stereo/stereo_matcher.h"
#include "robot/pose.h"
#include "robot/stereo_rig.h"
#include "robot/util/input_error.h"
#include "scenarios/train_job.h"
#include "scenes/world.h"
#include "tests/fresh_dir.h"

namespace vtrb::scenarios {
namespace {

using localization::learned::ReadDisparityPng;
using localization::learned::WriteDisparityPng;

std::filesystem::path TestDir(const std::string& name) {
  return vtrb::testing::FreshDir("dataset_" + name);
}

std::filesystem::path TinyConfig() {
  return std::filesystem::path(VTRB_TEST_DATA_DIR) / "dataset_tiny.yaml";
}

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A CSV file as rows of fields (header dropped after checking it).
std::vector<std::vector<std::string>> ReadCsv(const std::filesystem::path& file,
                                              const std::string& header) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, header) << file;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

/// The pose in fields [first, first + 7) of a row: x, y, z, qw, qx, qy, qz.
Pose3 PoseAt(const std::vector<std::string>& row, std::size_t first) {
  const auto v = [&](std::size_t i) { return std::stod(row.at(first + i)); };
  Pose3 T = Pose3::Identity();
  T.translation() = Eigen::Vector3d(v(0), v(1), v(2));
  T.linear() = Eigen::Quaterniond(v(3), v(4), v(5), v(6)).normalized().toRotationMatrix();
  return T;
}

/// The tiny dataset, generated once for the suite (it renders), in a directory of this process:
/// ctest runs each test in its own process, two at a time.
class TinyDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      dir_ = new std::filesystem::path(TestDir("tiny_" + std::to_string(::getpid())));
      result_ =
          new DatasetResult(GenerateDataset(LoadDatasetConfig(TinyConfig()), *dir_ / "out", {}));
    } catch (const std::exception& e) {
      setup_error_ = e.what();  // reported by SetUp: a failure here would count as a skip
    }
  }
  static void TearDownTestSuite() {
    if (dir_ != nullptr) std::filesystem::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  void SetUp() override {
    ASSERT_TRUE(setup_error_.empty()) << "generating the tiny dataset: " << setup_error_;
  }
  static std::filesystem::path out() { return *dir_ / "out"; }
  static std::filesystem::path* dir_;
  static DatasetResult* result_;
  static std::string setup_error_;
};
std::filesystem::path* TinyDataset::dir_ = nullptr;
DatasetResult* TinyDataset::result_ = nullptr;
std::string TinyDataset::setup_error_;

constexpr const char* kFramesHeader = "frame,run,world,datetime,vertex,route_m,x,y,z,qw,qx,qy,qz";
constexpr const char* kPairsHeader = "source,target,x,y,z,qw,qx,qy,qz";

TEST_F(TinyDataset, HasTheDocumentedFiles) {
  // 5 vertices (4 m every 1 m) x 2 conditions.
  EXPECT_EQ(result_->frames, 10);
  std::ifstream in(out() / "dataset.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  EXPECT_EQ(manifest.at("format"), "vtrbench-dataset");
  EXPECT_EQ(manifest.at("version"), 2);
  EXPECT_EQ(manifest.at("width"), 512);
  EXPECT_EQ(manifest.at("height"), 384);
  EXPECT_EQ(manifest.at("disparity_scale"), 16);
  EXPECT_EQ(manifest.at("frames"), 10);
  EXPECT_EQ(manifest.at("train_pairs"), 40);
  EXPECT_EQ(manifest.at("validation_pairs"), 10);
  EXPECT_EQ(manifest.at("rig").at("T_vehicle_left").size(), 16u);
  EXPECT_NEAR(manifest.at("rig").at("fu").get<double>(), 388.4, 1e-9);
  EXPECT_NEAR(manifest.at("rig").at("baseline_m").get<double>(), 0.24, 1e-9);
  EXPECT_EQ(manifest.at("config").get<std::string>(), ReadText(TinyConfig()));
  const nlohmann::json& runs = manifest.at("runs");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].at("world"), "train_yard");
  EXPECT_EQ(runs[0].at("datetime"), "2021-08-03T12:00");
  EXPECT_EQ(runs[0].at("headlights"), false);
  EXPECT_EQ(runs[1].at("datetime"), "2021-08-03T23:00");
  EXPECT_EQ(runs[1].at("headlights"), true);
  EXPECT_EQ(runs[1].at("frames"), 5);

  const auto frames = ReadCsv(out() / "frames.csv", kFramesHeader);
  ASSERT_EQ(frames.size(), 10u);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(frames[f].size(), 13u);
    EXPECT_EQ(std::stoi(frames[f][0]), static_cast<int>(f));
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06zu", f);
    const cv::Mat left = cv::imread((out() / "frames" / (std::string(stem) + "_left.png")).string(),
                                    cv::IMREAD_UNCHANGED);
    EXPECT_EQ(left.type(), CV_8UC3);
    EXPECT_EQ(left.cols, 512);
    EXPECT_EQ(left.rows, 384);
    const cv::Mat disparity =
        ReadDisparityPng(out() / "frames" / (std::string(stem) + "_disparity.png"));
    EXPECT_EQ(disparity.cols, 512);
    EXPECT_GT(cv::countNonZero(disparity), 512 * 384 / 10) << "frame " << f;
  }
  // The vehicle is near the route: the frames of one vertex in both runs are close.
  for (int v = 0; v < 5; ++v) {
    EXPECT_LT((PoseAt(frames[v], 6).translation() - PoseAt(frames[5 + v], 6).translation()).norm(),
              1.0);
  }
  EXPECT_EQ(frames[5][3], "2021-08-03T23:00:00");
  EXPECT_EQ(frames[9][3], "2021-08-03T23:00:04");  // 4 m at 1 m/s
  EXPECT_FALSE(std::filesystem::exists(out() / "worlds.tmp"));
}

TEST_F(TinyDataset, PairsAreCrossRunNearbyAndCarryTheRelativePose) {
  const auto frames = ReadCsv(out() / "frames.csv", kFramesHeader);
  std::map<std::string, std::set<int>> used;
  for (const std::string split : {"train", "validation"}) {
    const auto pairs = ReadCsv(out() / ("pairs_" + split + ".csv"), kPairsHeader);
    EXPECT_EQ(pairs.size(), split == "train" ? 40u : 10u);
    for (const auto& pair : pairs) {
      const int source = std::stoi(pair.at(0));
      const int target = std::stoi(pair.at(1));
      const auto& s = frames.at(source);
      const auto& t = frames.at(target);
      EXPECT_NE(s[1], t[1]) << "same run";
      EXPECT_EQ(s[2], t[2]) << "same world";
      EXPECT_LE(std::abs(std::stoi(s[4]) - std::stoi(t[4])), 1);
      // T_target_source = T_world_target^-1 T_world_source.
      const Pose3 expected = PoseAt(t, 6).inverse() * PoseAt(s, 6);
      const Pose3 stored = PoseAt(pair, 2);
      EXPECT_LT((expected.translation() - stored.translation()).norm(), 1e-5);
      EXPECT_LT((expected.linear() - stored.linear()).norm(), 1e-5);
      used[split].insert(source);
      used[split].insert(target);
    }
  }
  // The spatial split: no frame is in both, and validation frames are those of the second block.
  for (int f : used["validation"]) EXPECT_EQ(used["train"].count(f), 0u) << f;
  for (int f : used["validation"]) EXPECT_GE(std::stoi(frames[f][4]), 3);
  for (int f : used["train"]) EXPECT_LE(std::stoi(frames[f][4]), 2);
}

/// Over a pair's source pixels with a point, the share whose |z' - z| / z is above 2%, where z' is
/// the depth `T_target_source` (vehicle frames) gives the point in the target camera and z the
/// target's own depth at the pixel it projects to. The points that leave the image or hide are left
/// out.
double DepthDisagreement(const cv::Mat& source, const cv::Mat& target, const Pose3& T_ts,
                         const nlohmann::json& rig) {
  const double fu = rig.at("fu"), fv = rig.at("fv"), cu = rig.at("cu"), cv = rig.at("cv");
  const double baseline = rig.at("baseline_m");
  Eigen::Matrix4d T_vehicle_left;
  for (int i = 0; i < 16; ++i) T_vehicle_left(i / 4, i % 4) = rig.at("T_vehicle_left")[i];
  const Pose3 T_vl(T_vehicle_left);
  const Pose3 T_camera = T_vl.inverse() * T_ts * T_vl;
  std::vector<double> disagreement;
  for (int v = 0; v < source.rows; v += 4) {
    for (int u = 0; u < source.cols; u += 4) {
      const float d = source.at<float>(v, u);
      if (d <= 0.0f) continue;
      const double z = fu * baseline / d;
      const Eigen::Vector3d p = T_camera * Eigen::Vector3d((u - cu) * z / fu, (v - cv) * z / fv, z);
      const int tu = static_cast<int>(std::lround(fu * p.x() / p.z() + cu));
      const int tv = static_cast<int>(std::lround(fv * p.y() / p.z() + cv));
      if (p.z() <= 0.1 || tu < 0 || tv < 0 || tu >= target.cols || tv >= target.rows) continue;
      const float seen = target.at<float>(tv, tu);
      if (seen <= 0.0f) continue;
      const double seen_z = fu * baseline / seen;
      if (seen_z < 0.9 * p.z()) continue;  // hidden behind something nearer
      disagreement.push_back(std::abs(seen_z - p.z()) / p.z());
    }
  }
  EXPECT_GT(disagreement.size(), 1000u);
  const auto off =
      std::count_if(disagreement.begin(), disagreement.end(), [](double e) { return e > 0.02; });
  return static_cast<double>(off) / std::max<std::size_t>(disagreement.size(), 1);
}

TEST_F(TinyDataset, TheGroundTruthPoseCarriesEachSourcePointOntoTheTargetsSurface) {
  // The disparity is the rendered depth's, and the pairs' poses are the vehicles': a source
  // point moved by the pose lands where the target sees a surface at the same depth, but for
  // edges (2 to 3% of the points here). Without the motion four times as many disagree (on flat
  // ground the depth of a row does not change with a step or a turn; everything else does).
  std::ifstream in(out() / "dataset.json");
  const nlohmann::json rig = nlohmann::json::parse(in).at("rig");
  const auto disparity_of = [&](int frame) {
    return ReadDisparityPng(localization::learned::DisparityImagePath(out(), frame));
  };
  for (const auto& pair : ReadCsv(out() / "pairs_validation.csv", kPairsHeader)) {
    const cv::Mat source = disparity_of(std::stoi(pair[0]));
    const cv::Mat target = disparity_of(std::stoi(pair[1]));
    const std::string name = pair[0] + " to " + pair[1];
    EXPECT_LT(DepthDisagreement(source, target, PoseAt(pair, 2), rig), 0.04) << name;
    EXPECT_GT(DepthDisagreement(source, target, Pose3::Identity(), rig), 0.07) << name;
  }
}

TEST_F(TinyDataset, SameConfigGivesTheSameBytesThroughTheCli) {
  const auto again = *dir_ / "again";
  const std::string command = std::string(VTRB_CLI_PATH) + " dataset " + TinyConfig().string() +
                              " --out " + again.string() + " > " + (*dir_ / "cli.log").string() +
                              " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadText(*dir_ / "cli.log");
  for (const std::string file :
       {"frames.csv", "pairs_train.csv", "pairs_validation.csv", "dataset.json",
        "frames/000000_left.png", "frames/000007_left.png", "frames/000007_disparity.png"}) {
    EXPECT_EQ(ReadText(out() / file), ReadText(again / file)) << file;
  }
}

TEST_F(TinyDataset, KilledPartWayARerunGivesTheSameBytes) {
  // SIGKILL at a seeded random point after the first frame is written; the folder is marked
  // incomplete (no dataset.json) and the rerun into it writes the uninterrupted run's bytes.
  const auto killed = *dir_ / "killed";
  std::filesystem::remove_all(killed);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execl(VTRB_CLI_PATH, VTRB_CLI_PATH, "dataset", TinyConfig().c_str(), "--out", killed.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::mt19937_64 rng(43);
  while (!std::filesystem::exists(killed / "frames" / "000000_left.png") &&
         ::waitpid(pid, nullptr, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 300));
  const bool alive = ::waitpid(pid, nullptr, WNOHANG) == 0;
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ASSERT_TRUE(alive) << "it ended before the kill";
  EXPECT_FALSE(std::filesystem::exists(killed / "dataset.json"));  // incomplete, and says so

  const std::string command = std::string(VTRB_CLI_PATH) + " dataset " + TinyConfig().string() +
                              " --out " + killed.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const std::string file :
       {"frames.csv", "pairs_train.csv", "pairs_validation.csv", "dataset.json",
        "frames/000000_left.png", "frames/000007_left.png", "frames/000007_disparity.png"}) {
    EXPECT_EQ(ReadText(out() / file), ReadText(killed / file)) << file;
  }
  for (const auto& entry : std::filesystem::recursive_directory_iterator(killed)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST(Dataset, DisparityPngKeepsSgbmDisparityToASixteenthOfAPixel) {
  // A random texture seen 6 px apart by the two eyes; SGBM; the PNG round trip.
  const robot::StereoRig rig({});
  robot::RgbImage left(rig.width(), rig.height());
  robot::RgbImage right(rig.width(), rig.height());
  std::mt19937 rng(3);
  std::vector<std::uint8_t> texture(static_cast<std::size_t>(rig.width() + 8) * rig.height());
  for (auto& t : texture) t = static_cast<std::uint8_t>(rng() % 256);
  for (int v = 0; v < rig.height(); ++v) {
    for (int u = 0; u < rig.width(); ++u) {
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = (static_cast<std::size_t>(v) * rig.width() + u) * 3 + c;
        left.pixels[i] = texture[static_cast<std::size_t>(v) * (rig.width() + 8) + u];
        right.pixels[i] = texture[static_cast<std::size_t>(v) * (rig.width() + 8) + u + 6];
      }
    }
  }
  const localization::StereoMatcher matcher(rig, {});
  const cv::Mat disparity = matcher.Match(left, right).disparity;
  const auto file = TestDir("png") / "d.png";
  WriteDisparityPng(file, disparity);
  const cv::Mat back = ReadDisparityPng(file);
  ASSERT_EQ(back.size(), disparity.size());
  int valid = 0;
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; ++u) {
      const float d = disparity.at<float>(v, u);
      if (d <= 0) {
        EXPECT_EQ(back.at<float>(v, u), 0.0f);
      } else {
        EXPECT_NEAR(back.at<float>(v, u), d, 1.0 / 32.0 + 1e-6);
        ++valid;
      }
    }
  }
  EXPECT_GT(valid, disparity.rows * disparity.cols / 2);
}

/// Writes `text` as a dataset file and expects LoadDatasetConfig to fail naming `line` and `field`.
void ExpectInputError(const std::string& text, const std::string& line, const std::string& field) {
  const auto file = TestDir("bad") / "bad.yaml";
  std::ofstream(file) << text;
  try {
    LoadDatasetConfig(file);
    FAIL() << "no error for\n" << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.yaml:" + line + ":"), std::string::npos) << message;
    EXPECT_NE(message.find(field), std::string::npos) << message;
  }
}

TEST(Dataset, BadFilesNameLineAndField) {
  const std::string head = "name: bad\n";
  const std::string conditions =
      "conditions:\n  - {datetime: \"2021-08-03 12:00\"}\n  - {datetime: \"2021-08-03 03:00\"}\n";
  ExpectInputError(head + "worlds:\n  - {world: train_yard}\n" + conditions + "sed: 3\n", "7",
                   "'sed'");
  ExpectInputError(head + "worlds:\n  - {world: train_yrad}\n" + conditions, "3",
                   "'worlds[0].world'");
  ExpectInputError(head + "worlds:\n  - {world: campus}\n" + conditions, "3", "'worlds[0].world'");

  // A world of the user's own is held out unless its file marks it for training.
  const auto worlds = TestDir("own_worlds");
  const std::string world = "route: {points: [[0, 0], [30, 0]]}\n";
  std::ofstream(worlds / "held_out.yaml") << "name: held_out\n" << world;
  std::ofstream(worlds / "for_training.yaml") << "name: for_training\ntraining: true\n" << world;
  ExpectInputError(
      head + "worlds:\n  - {world: " + (worlds / "held_out.yaml").string() + "}\n" + conditions,
      "3", "'worlds[0].world' must be a world whose file sets 'training: true'");
  const auto own = TestDir("own") / "own.yaml";
  std::ofstream(own) << head << "worlds:\n  - {world: " << (worlds / "for_training.yaml").string()
                     << "}\n"
                     << conditions;
  EXPECT_EQ(LoadDatasetConfig(own).worlds.at(0).world, (worlds / "for_training.yaml").string());
  // So are the shipped test worlds, which say nothing, and the training worlds say so.
  EXPECT_FALSE(scenes::LoadWorldDescription(scenes::ResolveWorldFile("campus")).training);
  EXPECT_TRUE(scenes::LoadWorldDescription(scenes::ResolveWorldFile("train_yard")).training);
  EXPECT_TRUE(scenes::LoadWorldDescription(scenes::ResolveWorldFile("train_meadow")).training);
  ExpectInputError(head + "worlds:\n  - {world: train_yard}\n" +
                       "conditions:\n  - {datetime: \"2021-08-03 25:00\"}\n"
                       "  - {datetime: \"2021-08-03 03:00\"}\n",
                   "5", "'conditions[0].datetime'");
  ExpectInputError(
      head + "worlds:\n  - {world: train_yard}\n" + conditions + "pairs: {max_vertex_offset: -1}\n",
      "7", "'pairs.max_vertex_offset'");
}

TEST(Dataset, ShippedConfigUsesOnlyTrainingWorlds) {
  const DatasetConfig d = LoadDatasetConfig(std::filesystem::path(VTRB_TEST_DATA_DIR) / ".." /
                                            ".." / "scenarios" / "dataset_train.yaml");
  ASSERT_FALSE(d.worlds.empty());
  EXPECT_FALSE(d.allow_test_worlds);
  for (const DatasetWorld& w : d.worlds) {
    EXPECT_TRUE(w.world == "train_meadow" || w.world == "train_yard") << w.world;
  }
  EXPECT_GE(d.conditions.size(), 8u);
}

TEST(TrainConfig, ShippedFileRoundTripsAndAnInitialModelIsRelativeToItsFile) {
  const auto shipped =
      std::filesystem::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "scenarios" / "train_learned.yaml";
  const localization::learned::TrainerConfig config = LoadTrainConfig(shipped);
  EXPECT_EQ(config.width, 8);
  EXPECT_EQ(config.input_divisor, 2);
  EXPECT_TRUE(config.initial_model.empty());
  // The fine-tuning variant starts from the shipped model.
  const auto variants = shipped.parent_path() / "studies" / "learned_training_variants";
  const localization::learned::TrainerConfig finetune = LoadTrainConfig(variants / "finetune.yaml");
  EXPECT_TRUE(std::filesystem::equivalent(
      finetune.initial_model,
      shipped.parent_path() / ".." / "localization" / "learned" / "model" / "unet_m8.pt"));

  // The effective configuration reads back to the same one; an initial model is resolved against
  // the directory of the file that names it.
  const auto dir = TestDir("train_config");
  localization::learned::TrainerConfig relative = config;
  relative.initial_model = "models/m.pt";
  std::ofstream(dir / "t.yaml") << TrainConfigYaml(relative);
  const localization::learned::TrainerConfig read = LoadTrainConfig(dir / "t.yaml");
  EXPECT_EQ(read.width, config.width);
  EXPECT_EQ(read.learning_rate, config.learning_rate);
  EXPECT_EQ(read.loss.pose_weight_y, config.loss.pose_weight_y);
  EXPECT_EQ(read.initial_model, (dir / "models" / "m.pt").lexically_normal().string());
  std::ofstream(dir / "again.yaml") << TrainConfigYaml(read);
  EXPECT_EQ(LoadTrainConfig(dir / "again.yaml").initial_model, read.initial_model);
  // Flags and any path read back: independent crops, and a path with ": " and quotes in it.
  localization::learned::TrainerConfig odd = config;
  odd.independent_crops = true;
  odd.initial_model = (dir / "a: \"b\".pt").string();
  std::ofstream(dir / "odd.yaml") << TrainConfigYaml(odd);
  const localization::learned::TrainerConfig odd_read = LoadTrainConfig(dir / "odd.yaml");
  EXPECT_TRUE(odd_read.independent_crops);
  EXPECT_EQ(odd_read.initial_model, odd.initial_model);
  EXPECT_FALSE(config.independent_crops);
  // The independent-crops variant fine-tunes the shipped model.
  const localization::learned::TrainerConfig crops = LoadTrainConfig(variants / "crops.yaml");
  EXPECT_TRUE(crops.independent_crops);
  EXPECT_TRUE(std::filesystem::equivalent(crops.initial_model, finetune.initial_model));
  // The full-size file fine-tunes it at the scale the localizer runs it.
  const localization::learned::TrainerConfig full = LoadTrainConfig(variants / "full.yaml");
  EXPECT_EQ(full.input_divisor, 1);
  EXPECT_EQ(full.width, config.width);
  EXPECT_TRUE(std::filesystem::equivalent(full.initial_model, finetune.initial_model));

  // A misspelt key is an error naming the file, line and key.
  std::ofstream(dir / "bad.yaml") << "width: 8\ninitial_modle: m.pt\n";
  try {
    LoadTrainConfig(dir / "bad.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.yaml:2:"), std::string::npos) << message;
    EXPECT_NE(message.find("initial_modle"), std::string::npos) << message;
  }
}

TEST(TrainConfig, ABaseFileGivesTheValuesItsVariantDoesNotChange) {
  const auto dir = TestDir("train_config_base");
  std::filesystem::create_directories(dir / "variants");
  std::ofstream(dir / "base.yaml") << "width: 8\nlearning_rate: 5.0e-4\ninitial_model: m.pt\n"
                                      "loss:\n  temperature: 0.02\n  keypoint_weight: 3\n";
  std::ofstream(dir / "variants" / "v.yaml")
      << "base: ../base.yaml\nlearning_rate: 1.0e-4\nloss:\n  keypoint_weight: 1\n";
  const localization::learned::TrainerConfig v = LoadTrainConfig(dir / "variants" / "v.yaml");
  EXPECT_EQ(v.width, 8);                      // from the base
  EXPECT_DOUBLE_EQ(v.learning_rate, 1.0e-4);  // the variant's
  EXPECT_DOUBLE_EQ(v.loss.temperature, 0.02);
  EXPECT_DOUBLE_EQ(v.loss.keypoint_weight, 1.0);
  EXPECT_EQ(v.crop_width, localization::learned::TrainerConfig{}.crop_width);  // neither's
  // The base's initial model stays relative to the base, not to the variant.
  EXPECT_EQ(v.initial_model, (dir / "m.pt").lexically_normal().string());

  // A missing base and a cycle are errors naming the file, line and key.
  const auto expect_error = [&](const std::filesystem::path& file, const std::string& where) {
    try {
      LoadTrainConfig(file);
      FAIL() << "no error for " << file;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(where), std::string::npos) << message;
      EXPECT_NE(message.find("base"), std::string::npos) << message;
    }
  };
  std::ofstream(dir / "missing.yaml") << "width: 8\nbase: nowhere.yaml\n";
  expect_error(dir / "missing.yaml", "missing.yaml:2:");
  std::ofstream(dir / "a.yaml") << "base: b.yaml\n";
  std::ofstream(dir / "b.yaml") << "base: a.yaml\n";
  expect_error(dir / "a.yaml", ".yaml:1:");
}

}  // namespace
}  // namespace vtrb::scenarios
