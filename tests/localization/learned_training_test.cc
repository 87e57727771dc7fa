#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <csignal>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <thread>

#include "localization/learned/dataset.h"
#include "localization/learned/model_file.h"
#include "localization/learned/network.h"
#include "localization/learned/trainer.h"
#include "robot/stereo_rig.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

namespace fs = std::filesystem;

/// A tiny dataset in the `vtrbench dataset` format: textured frontal planes at a constant
/// disparity; each target is its source shifted sideways by a few pixels, which is the camera
/// moving along its x axis by shift * depth / f.
fs::path WriteTinyDataset(const fs::path& dir, int pairs) {
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const int width = 96, height = 64;
  const double focal = 100.0, disparity = 10.0, baseline = 0.24;
  const double depth = baseline * focal / disparity;  // 2.4 m
  const robot::StereoRig rig({.width = width, .height = height, .focal_px = focal});
  std::mt19937 rng(5);
  std::ofstream train(dir / "pairs_train.csv"), validation(dir / "pairs_validation.csv");
  train << "source,target,x,y,z,qw,qx,qy,qz\n";
  validation << "source,target,x,y,z,qw,qx,qy,qz\n";
  int frame = 0;
  for (int p = 0; p < pairs; ++p) {
    // A random blob texture wider than the image, cut at two offsets.
    cv::Mat noise(height, width + 16, CV_8UC3);
    cv::randu(noise, 0, 255);
    cv::GaussianBlur(noise, noise, {0, 0}, 1.5);
    cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
    const int shift = 2 + static_cast<int>(rng() % 5);
    const cv::Mat source = noise(cv::Rect(8, 0, width, height));
    const cv::Mat target = noise(cv::Rect(8 - shift, 0, width, height));  // content moves right
    const cv::Mat disparity_png(height, width, CV_16UC1, cv::Scalar(disparity * 16));
    for (const cv::Mat& image : {source, target}) {
      char name[64];
      std::snprintf(name, sizeof(name), "%06d_left.png", frame);
      cv::Mat bgr;
      cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
      cv::imwrite((dir / "frames" / name).string(), bgr);
      std::snprintf(name, sizeof(name), "%06d_disparity.png", frame);
      cv::imwrite((dir / "frames" / name).string(), disparity_png);
      ++frame;
    }
    // Content moving right by `shift` px: the target camera sits shift * depth / f to the left,
    // so source points are that much further right (+x) in the target camera.
    Pose3 T_camera = Pose3::Identity();
    T_camera.translation() = Eigen::Vector3d(shift * depth / focal, 0, 0);
    const Pose3 T = rig.T_vehicle_left() * T_camera * rig.T_vehicle_left().inverse();
    const Eigen::Quaterniond q(T.linear());
    std::ofstream& out = p % 4 == 3 ? validation : train;
    out << frame - 2 << "," << frame - 1 << "," << T.translation().x() << "," << T.translation().y()
        << "," << T.translation().z() << "," << q.w() << "," << q.x() << "," << q.y() << ","
        << q.z() << "\n";
  }
  const Eigen::Matrix4d M = rig.T_vehicle_left().matrix();
  std::ofstream meta(dir / "dataset.json");
  meta << "{\"format\": \"vtrbench-dataset\", \"version\": 2, \"width\": " << width
       << ", \"height\": " << height << ", \"rig\": {\"fu\": " << focal << ", \"fv\": " << focal
       << ", \"cu\": " << rig.cu() << ", \"cv\": " << rig.cv() << ", \"baseline_m\": " << baseline
       << ", \"T_vehicle_left\": [";
  for (int i = 0; i < 16; ++i) meta << (i ? "," : "") << M(i / 4, i % 4);
  meta << "]}, \"disparity_scale\": 16, \"frames\": " << frame << ", \"runs\": [";
  // Two runs: the first half of the frames by day, the second at night.
  meta << "{\"first_frame\": 0, \"frames\": " << frame / 2
       << ", \"sun_elevation_deg\": 40, \"fog_density_per_m\": 0}, {\"first_frame\": " << frame / 2
       << ", \"frames\": " << frame - frame / 2
       << ", \"sun_elevation_deg\": -20, \"fog_density_per_m\": 0}]}";
  return dir;
}

/// The rows of `out`/history.csv, every column as a number.
std::vector<std::vector<double>> ReadHistory(const fs::path& out) {
  std::ifstream history(out / "history.csv");
  std::string line;
  std::getline(history, line);
  const auto columns = std::count(line.begin(), line.end(), ',') + 1;
  std::vector<std::vector<double>> rows;
  while (std::getline(history, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<double> row(columns);
    for (double& value : row) fields >> value;
    rows.push_back(row);
  }
  return rows;
}

TrainerConfig TinyConfig() {
  TrainerConfig config;
  config.width = 4;
  config.crop_width = 64;
  config.crop_height = 48;
  config.batch_size = 2;
  config.learning_rate = 3e-3;
  config.max_epochs = 6;
  config.pose_loss_from_epoch = 3;
  config.threads = 2;
  config.device = "cpu";
  return config;
}

TEST(LoadDataset, ReadsTheFormatAndRejectsAnIncompleteOne) {
  const fs::path dir = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_load", 8);
  const Dataset dataset = LoadDataset(dir);
  EXPECT_EQ(dataset.frames, 16);
  EXPECT_EQ(dataset.train.size(), 6u);
  EXPECT_EQ(dataset.validation.size(), 2u);
  EXPECT_EQ(dataset.width, 96);
  EXPECT_TRUE(fs::exists(dataset.LeftImage(15)));
  ASSERT_EQ(dataset.lighting.size(), 16u);
  EXPECT_EQ(dataset.lighting[7], Lighting::kDay);
  EXPECT_EQ(dataset.lighting[8], Lighting::kNight);
  fs::remove(dir / "dataset.json");
  try {
    LoadDataset(dir);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("dataset.json"), std::string::npos);
  }
}

TEST(Lighting, ClassesFollowTheTargetsDefinitions) {
  EXPECT_EQ(LightingOf(-7.0, 0.03), Lighting::kFog);  // pre-dawn fog
  EXPECT_EQ(LightingOf(40.0, 0.005), Lighting::kFog);
  EXPECT_EQ(LightingOf(7.7, 0.00015), Lighting::kLowSun);  // the fog rule's tail: haze
  EXPECT_EQ(LightingOf(-6.5, 0.0), Lighting::kNight);
  EXPECT_EQ(LightingOf(-5.5, 0.0), Lighting::kLowSun);
  EXPECT_EQ(LightingOf(14.9, 0.0), Lighting::kLowSun);
  EXPECT_EQ(LightingOf(15.0, 0.0), Lighting::kDay);
  EXPECT_EQ(PairLighting(Lighting::kDay, Lighting::kNight), Lighting::kNight);
  EXPECT_EQ(PairLighting(Lighting::kFog, Lighting::kDay), Lighting::kFog);
  EXPECT_EQ(PairLighting(Lighting::kDay, Lighting::kDay), Lighting::kDay);
  EXPECT_FALSE(PairLighting(Lighting::kNight, Lighting::kFog).has_value());
  EXPECT_STREQ(LightingName(Lighting::kLowSun), "low_sun");
}

TEST(Train, AFewEpochsLowerTheLossAndResumeContinues) {
  const fs::path data = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_data", 16);
  const fs::path out = fs::temp_directory_path() / "vtrb_learned_train";
  fs::remove_all(out);
  TrainerConfig config = TinyConfig();
  config.max_epochs = 2;  // keypoint loss only: epochs 1 and 2
  const TrainResult first = Train(config, data, out);
  EXPECT_EQ(first.epochs_run, 2);
  EXPECT_FALSE(first.resumed);
  EXPECT_TRUE(fs::exists(out / "model.pt"));
  EXPECT_TRUE(fs::exists(out / "checkpoint.pt"));
  EXPECT_TRUE(fs::exists(out / "loss_curve.png"));

  // Resume to epoch 8 from the checkpoint; the history keeps the first two epochs.
  config.max_epochs = 8;
  const TrainResult second = Train(config, data, out);
  EXPECT_TRUE(second.resumed);
  EXPECT_EQ(second.epochs_run, 8);
  const std::vector<std::vector<double>> rows = ReadHistory(out);
  ASSERT_EQ(rows.size(), 8u);
  // The validation keypoint loss falls over the keypoint-only epochs, and the validation loss
  // (keypoint and pose; epochs 3 to 8 share one definition) falls by more than half over the
  // epochs with the pose loss. Validation, not the training loss: with two pairs a batch and
  // random crops, an epoch's training loss moves with the crops it drew, and on one machine it
  // was higher at epoch 6 than at epoch 3 while the validation loss fell twentyfold.
  EXPECT_LT(rows[1][7], rows[0][7]);
  EXPECT_LT(rows[7][2], 0.5 * rows[2][2]);
  // The validation pose error is below the pairs' motion (0.05 to 0.14 m) at the end.
  EXPECT_LT(rows[7][3], 0.05);

  // EvaluateModel on the best model gives its epoch's validation (the file holds float16
  // weights, so within a few percent). Of the four validation pairs two are of day frames and
  // two of night frames: night against night is in no group (the groups are against day).
  const auto best = *std::min_element(rows.begin(), rows.end(),
                                      [](const auto& a, const auto& b) { return a[2] < b[2]; });
  const EpochRecord evaluated = EvaluateModel(config, data, out / "model.pt");
  EXPECT_NEAR(evaluated.validation_loss, best[2], 0.05 * best[2]);
  EXPECT_LT(evaluated.validation_translation_m, 0.05);
  EXPECT_EQ(evaluated.by_lighting[static_cast<int>(Lighting::kDay)].pairs, 2);
  EXPECT_EQ(evaluated.by_lighting[static_cast<int>(Lighting::kNight)].pairs, 0);
  EXPECT_EQ(evaluated.by_lighting[static_cast<int>(Lighting::kFog)].pairs, 0);
  std::ifstream lighting_csv(out / "validation_by_lighting.csv");
  std::string header;
  std::getline(lighting_csv, header);
  EXPECT_EQ(header, "epoch,lighting,pairs,translation_m,yaw_deg,verified_matches");

  // A new run started from the trained model (fine tuning) validates like it from its first
  // epoch, far better than the first epoch from random weights.
  const fs::path tuned_out = fs::temp_directory_path() / "vtrb_learned_train_tuned";
  fs::remove_all(tuned_out);
  TrainerConfig tuned = TinyConfig();
  tuned.max_epochs = 1;
  tuned.learning_rate = 1e-6;
  tuned.initial_model = (out / "model.pt").string();
  const TrainResult fine = Train(tuned, data, tuned_out);
  EXPECT_FALSE(fine.resumed);
  EXPECT_EQ(fine.initialised_from, tuned.initial_model);
  const std::vector<std::vector<double>> tuned_rows = ReadHistory(tuned_out);
  ASSERT_EQ(tuned_rows.size(), 1u);
  EXPECT_LT(tuned_rows[0][3], 0.05);
  EXPECT_LT(tuned_rows[0][2], 0.5 * rows[0][2]);
  // An initial model of another width is refused, naming the file.
  fs::remove_all(tuned_out);
  tuned.width = 8;
  try {
    Train(tuned, data, tuned_out);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("model.pt"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("width 4"), std::string::npos);
  }
  // One trained at another input divisor starts a run at the run's divisor: the weights do not
  // depend on the scale. With a learning rate of 1e-6 they stay the initial model's.
  fs::remove_all(tuned_out);
  tuned.width = 4;
  tuned.input_divisor = 2;
  tuned.crop_width = 32;
  tuned.crop_height = 32;
  const TrainResult shrunk = Train(tuned, data, tuned_out);
  EXPECT_EQ(shrunk.initialised_from, tuned.initial_model);
  const UNet initial = LoadModel(out / "model.pt");
  const UNet tuned_model = LoadModel(tuned_out / "model.pt");
  EXPECT_EQ(initial->input_divisor(), 1);
  EXPECT_EQ(tuned_model->input_divisor(), 2);
  const auto initial_weights = initial->named_parameters();
  for (const auto& item : tuned_model->named_parameters()) {
    EXPECT_TRUE(torch::allclose(item.value(), initial_weights[item.key()], 0.0, 1e-3))
        << item.key();
  }

  // A checkpoint of another width is refused, naming the file.
  config.width = 8;
  try {
    Train(config, data, out);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("checkpoint.pt"), std::string::npos);
  }
}

/// Every parameter and buffer of two models is the same, bit for bit.
void ExpectSameModel(const fs::path& a, const fs::path& b) {
  UNet first = LoadModel(a);
  UNet second = LoadModel(b);
  auto second_tensors = second->named_parameters();
  for (const auto& item : first->named_parameters()) {
    EXPECT_TRUE(torch::equal(item.value(), second_tensors[item.key()])) << item.key();
  }
  auto second_buffers = second->named_buffers();
  for (const auto& item : first->named_buffers()) {
    EXPECT_TRUE(torch::equal(item.value(), second_buffers[item.key()])) << item.key();
  }
}

/// history.csv without its wall-time column.
std::vector<std::vector<double>> HistoryWithoutSeconds(const fs::path& out) {
  std::vector<std::vector<double>> rows = ReadHistory(out);
  for (auto& row : rows) row.erase(row.begin() + 6);  // "seconds"
  return rows;
}

TEST(Train, TheSameSeedGivesTheSameModelAndAResumedRunTheUninterruptedOne) {
  // On the CPU with a fixed thread count (TinyConfig: 2), through the pose loss's first epoch.
  const fs::path data = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_same", 8);
  TrainerConfig config = TinyConfig();
  config.max_epochs = 3;
  const auto fresh = [](const std::string& name) {
    const fs::path out = fs::temp_directory_path() / name;
    fs::remove_all(out);
    return out;
  };
  const fs::path a = fresh("vtrb_learned_same_a");
  const fs::path b = fresh("vtrb_learned_same_b");
  const fs::path resumed = fresh("vtrb_learned_same_resumed");
  Train(config, data, a);
  Train(config, data, b);
  ExpectSameModel(a / "model.pt", b / "model.pt");
  EXPECT_EQ(HistoryWithoutSeconds(a), HistoryWithoutSeconds(b));

  // Stopped after one epoch, then resumed from its checkpoint to the third.
  TrainerConfig first_epoch = config;
  first_epoch.max_epochs = 1;
  Train(first_epoch, data, resumed);
  EXPECT_TRUE(Train(config, data, resumed).resumed);
  ExpectSameModel(a / "model.pt", resumed / "model.pt");
  EXPECT_EQ(HistoryWithoutSeconds(a), HistoryWithoutSeconds(resumed));
}

TEST(Train, KilledMidEpochTheCliResumesToTheUninterruptedModel) {
  // `vtrbench train` on the CPU with 2 threads, 6 epochs; killed with SIGKILL at a seeded random
  // point inside an epoch after the first checkpoint, then run again to the end.
  const fs::path data = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_kill", 16);
  const fs::path dir = fs::temp_directory_path() / "vtrb_learned_kill_runs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "train.yaml")
      << "width: 4\ncrop_width: 64\ncrop_height: 48\nbatch_size: 2\nlearning_rate: 3.0e-3\n"
         "max_epochs: 6\npose_loss_from_epoch: 3\nthreads: 2\ndevice: cpu\nseed: 3\n";
  const auto train = [&](const fs::path& out) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::execl(VTRB_CLI_PATH, VTRB_CLI_PATH, "train", (dir / "train.yaml").c_str(), "--data",
              data.c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    return pid;
  };
  const auto wait = [](pid_t pid) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(wait(train(dir / "whole")), 0);

  std::mt19937_64 rng(43);
  const pid_t killed = train(dir / "killed");
  while (!fs::exists(dir / "killed" / "checkpoint.pt") &&
         ::waitpid(killed, nullptr, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100 + rng() % 400));
  ASSERT_EQ(::waitpid(killed, nullptr, WNOHANG), 0) << "it ended before the kill";
  ::kill(killed, SIGKILL);
  ::waitpid(killed, nullptr, 0);
  EXPECT_LT(ReadHistory(dir / "killed").size(), 6u);
  ASSERT_EQ(wait(train(dir / "killed")), 0);
  ExpectSameModel(dir / "whole" / "model.pt", dir / "killed" / "model.pt");
  EXPECT_EQ(HistoryWithoutSeconds(dir / "whole"), HistoryWithoutSeconds(dir / "killed"));
  for (const auto& entry : fs::directory_iterator(dir / "killed")) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

/// Four epochs of the correspondence term alone (the keypoint term off, the pose term never on).
TrainerConfig CorrespondenceOnlyConfig() {
  TrainerConfig config = TinyConfig();
  config.max_epochs = 4;
  config.pose_loss_from_epoch = 5;
  config.loss.keypoint_weight = 0.0;
  config.loss.correspondence_weight = 1.0;
  return config;
}

TEST(Train, TheCorrespondenceLossFalls) {
  // The correspondence term's training loss falls by more than 10% over a few epochs.
  const fs::path data = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_data_corr", 16);
  const fs::path out = fs::temp_directory_path() / "vtrb_learned_train_corr";
  fs::remove_all(out);
  TrainerConfig config = CorrespondenceOnlyConfig();
  const TrainResult result = Train(config, data, out);
  ASSERT_EQ(result.epochs_run, 4);
  const std::vector<std::vector<double>> rows = ReadHistory(out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_GT(rows[0][1], 2.0);
  EXPECT_LT(rows[3][1], 0.9 * rows[0][1]);
  for (const auto& row : rows) {
    // The validation loss is its terms' sum: keypoint (weight 0), correspondence and pose.
    EXPECT_EQ(row[7], 0.0);
    EXPECT_GT(row[8], 0.0);
    EXPECT_NEAR(row[7] + row[8] + row[9], row[2], 1e-4 * row[2]);
    // Correct inference-style matches: a count, at most the 12 keypoints of a 64x48 crop.
    EXPECT_GE(row[10], 0.0);
    EXPECT_LE(row[10], 12.0);
  }

  // Resumed with another loss weight: the best model is judged anew from the resumed epoch.
  config.max_epochs = 5;
  config.loss.correspondence_weight = 0.5;
  const TrainResult resumed = Train(config, data, out);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_TRUE(resumed.loss_changed);
  EXPECT_EQ(resumed.best_epoch, 5);
}

TEST(Train, TheCorrespondenceLossFallsWithIndependentCrops) {
  // The target crop drawn apart from the source crop: the supervision follows the target's own
  // crop origin, and the correspondence loss still falls by more than 10%.
  const fs::path data = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_data_crops", 16);
  const fs::path out = fs::temp_directory_path() / "vtrb_learned_train_crops";
  fs::remove_all(out);
  TrainerConfig config = CorrespondenceOnlyConfig();
  config.independent_crops = true;
  ASSERT_EQ(Train(config, data, out).epochs_run, 4);
  const std::vector<std::vector<double>> rows = ReadHistory(out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_LT(rows[3][1], 0.9 * rows[0][1]);
}

TEST(Train, TheCorrespondenceLossFallsWithDensePoints) {
  // 64 random source pixels with a point a pair besides the 12 keypoints of a 64x48 crop.
  const fs::path data = WriteTinyDataset(fs::temp_directory_path() / "vtrb_learned_data_dense", 16);
  const fs::path out = fs::temp_directory_path() / "vtrb_learned_train_dense";
  fs::remove_all(out);
  TrainerConfig config = CorrespondenceOnlyConfig();
  config.loss.correspondence_points = 64;
  ASSERT_EQ(Train(config, data, out).epochs_run, 4);
  const std::vector<std::vector<double>> rows = ReadHistory(out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_LT(rows[3][1], 0.9 * rows[0][1]);
  EXPECT_GT(rows[3][8], 0.0);  // the validation's correspondence term
  config.loss.correspondence_points = 5000;
  EXPECT_THROW(config.Validate(), InputError);
}

TEST(Validate, NamesTheField) {
  TrainerConfig config = TinyConfig();
  config.crop_width = 50;
  try {
    config.Validate();
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("crop_width"), std::string::npos);
  }
  config = TinyConfig();
  config.loss.correspondence_weight = -1.0;
  try {
    config.Validate();
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("correspondence_weight"), std::string::npos);
  }
}

}  // namespace
}  // namespace vtrb::localization::learned
