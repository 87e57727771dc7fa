// libFuzzer target: the training checkpoint, DIR/checkpoint.pt, on arbitrary bytes. Only
// vtrb::localization::learned::Train reads it (resuming), so the target trains: on a tiny dataset
// of its own, with the settings the corpus's checkpoints were written with (width 1, 32x32 crops,
// seed 1) and one epoch at most. A checkpoint of that epoch, when accepted, then ends the run at
// once; one with no epoch in its history trains that epoch (a fraction of a second).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "localization/learned/trainer.h"
#include "robot/stereo_rig.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

namespace learned = vtrb::localization::learned;

/// A dataset of this process's own in the `vtrbench dataset` format: two 64x48 frames of noise at
/// a constant disparity, each pair of them (the same) for training and for validation.
std::filesystem::path TinyDataset() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("vtrbench_fuzz_" + std::to_string(::getpid())) / "dataset";
  std::filesystem::create_directories(dir / "frames");
  const int width = 64, height = 48;
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, 0, 255);
  const cv::Mat disparity(height, width, CV_16UC1, cv::Scalar(10 * 16));
  for (const char* frame : {"000000", "000001"}) {
    cv::imwrite((dir / "frames" / (std::string(frame) + "_left.png")).string(), image);
    cv::imwrite((dir / "frames" / (std::string(frame) + "_disparity.png")).string(), disparity);
  }
  for (const char* list : {"pairs_train.csv", "pairs_validation.csv"}) {
    std::ofstream(dir / list) << "source,target,x,y,z,qw,qx,qy,qz\n0,1,0,0,0,1,0,0,0\n";
  }
  vtrb::robot::StereoRig::Config camera;
  camera.width = width;
  camera.height = height;
  camera.focal_px = 50.0;
  const vtrb::robot::StereoRig rig(camera);
  std::ofstream meta(dir / "dataset.json");
  meta << "{\"format\": \"vtrbench-dataset\", \"version\": 2, \"width\": " << width
       << ", \"height\": " << height << ", \"rig\": {\"fu\": 50, \"fv\": 50, \"cu\": " << rig.cu()
       << ", \"cv\": " << rig.cv() << ", \"baseline_m\": " << rig.baseline()
       << ", \"T_vehicle_left\": [";
  const Eigen::Matrix4d T = rig.T_vehicle_left().matrix();
  for (int i = 0; i < 16; ++i) meta << (i ? "," : "") << T(i / 4, i % 4);
  meta << "]}, \"disparity_scale\": 16, \"frames\": 2, \"runs\": [{\"first_frame\": 0, "
          "\"frames\": 2, \"sun_elevation_deg\": 40, \"fog_density_per_m\": 0}]}";
  return dir;
}

/// The corpus's settings (tests/fuzz/README.md: how its checkpoints were made), on one CPU thread.
learned::TrainerConfig Config() {
  learned::TrainerConfig config;
  config.width = 1;
  config.crop_width = 32;
  config.crop_height = 32;
  config.batch_size = 1;
  config.max_epochs = 1;
  config.seed = 1;
  config.device = "cpu";
  config.threads = 1;
  return config;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dataset = TinyDataset();
  static const learned::TrainerConfig config = Config();
  return vtrb::fuzz::LoadInput(data, size, "checkpoint.pt", [](const std::filesystem::path& file) {
    learned::Train(config, dataset, file.parent_path());
  });
}
