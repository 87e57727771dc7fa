// Time of learned feature extraction on a 512x384 image (Google Benchmark), side by side, through
// the extractor that `features: learned` runs (network, keypoints, scores and descriptors at the
// best 1000 keypoints): the paper's published widths m = 16 and 32 on the full image, and the
// shipped setting m = 8 on the image shrunk to 256x192. Weights are random (the time does not
// depend on them). LibTorch uses 2 threads. Then the localizer's refinement of one keyframe's
// pooled matches (match_refinement.h) with the shipped model: 7 window vertices x 192 keypoints
// at its half size, x 768 on the full image. Then one training step of scenarios/train_learned.yaml
// (m = 8, three 192x144 pairs, one thread): the network alone (forward and backward of a sum of its
// outputs), and the whole PairLoss with its backward, without and with the correspondence loss's
// 256 extra points a pair, to show where a step's time goes.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "localization/learned/learned_extractor.h"
#include "localization/learned/losses.h"
#include "localization/learned/model_file.h"
#include "localization/learned/network.h"
#include "localization/learned/trainer.h"
#include "localization/matching/match_refinement.h"
#include "localization/stereo/stereo_features.h"

namespace vtrb::localization::learned {
namespace {

void Extract(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int divisor = static_cast<int>(state.range(1));
  torch::manual_seed(1);
  UNet network(width, divisor);
  const std::filesystem::path model = std::filesystem::temp_directory_path() /
                                      ("vtrbench_benchmark_m" + std::to_string(width) + ".pt");
  SaveModel(network, model);
  const auto extractor = MakeLearnedExtractor({.model = model, .threads = 2});
  robot::RgbImage image(512, 384);
  std::mt19937 rng(1);
  for (unsigned char& v : image.pixels) v = static_cast<unsigned char>(rng() % 256);
  for (auto _ : state) {
    benchmark::DoNotOptimize(extractor->Extract(image));
  }
  std::filesystem::remove(model);
}
BENCHMARK(Extract)
    ->ArgNames({"m", "divisor"})
    ->Args({32, 1})
    ->Args({16, 1})
    ->Args({8, 2})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

void RefineWindowMatches(benchmark::State& state) {
  const auto extractor =
      MakeLearnedExtractor({.threads = 2, .input_divisor = static_cast<int>(state.range(1))});
  robot::RgbImage image(512, 384);
  std::mt19937 rng(1);
  for (unsigned char& v : image.pixels) v = static_cast<unsigned char>(rng() % 256);
  const robot::StereoRig rig({});
  const StereoMatcher stereo(rig, {});
  DisparityMap disparity{cv::Mat(384, 512, CV_32F, cv::Scalar(10.0f))};
  const StereoFeatures live = MakeStereoFeatures(extractor->Extract(image), disparity, stereo, rig);
  // Every keypoint matched once per window vertex, to some keypoint's descriptor.
  std::vector<int> live_index;
  cv::Mat taught;
  const int count = static_cast<int>(live.features.size());
  for (int vertex = 0; vertex < 7; ++vertex) {
    for (int k = 0; k < count; ++k) {
      live_index.push_back(k);
      taught.push_back(live.features.descriptors.row(static_cast<int>(rng() % count)));
    }
  }
  const MatchRefinementConfig config{.levels = static_cast<int>(state.range(0))};
  for (auto _ : state) {
    benchmark::DoNotOptimize(RefineMatches(live, live_index, taught, config));
  }
  state.counters["matches"] = static_cast<double>(live_index.size());
}
BENCHMARK(RefineWindowMatches)
    ->ArgNames({"levels", "divisor"})
    ->Args({3, 0})
    ->Args({0, 0})
    ->Args({3, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

/// Three 192x144 pairs of random images with points on a plane 8 m ahead, all valid, 0.3 m apart.
PairBatch StepBatch() {
  constexpr int kPairs = 3, kWidth = 192, kHeight = 144;
  PairBatch batch;
  batch.source_images = torch::rand({kPairs, 3, kHeight, kWidth});
  batch.target_images = torch::rand({kPairs, 3, kHeight, kWidth});
  batch.intrinsics = {.fu = 200, .fv = 200, .cu = 96, .cv = 72, .baseline_m = 0.24};
  const torch::Tensor u = torch::arange(kWidth, torch::kFloat32).view({1, 1, 1, kWidth});
  const torch::Tensor v = torch::arange(kHeight, torch::kFloat32).view({1, 1, kHeight, 1});
  const torch::Tensor z = torch::full({kPairs, 1, kHeight, kWidth}, 8.0f);
  batch.source_points =
      torch::cat({(u - 96) / 25 * torch::ones_like(z), (v - 72) / 25 * torch::ones_like(z), z}, 1);
  batch.target_points = batch.source_points.clone();
  batch.source_valid = torch::ones({kPairs, 1, kHeight, kWidth});
  batch.target_valid = batch.source_valid.clone();
  batch.T_vehicle_camera = torch::eye(4);
  batch.T_target_source = torch::eye(4).repeat({kPairs, 1, 1});
  batch.T_target_source.select(2, 3).select(1, 2).fill_(0.3f);
  batch.crop_origin = torch::zeros({kPairs, 2});
  return batch;
}

void TrainStep(benchmark::State& state) {
  at::set_num_threads(1);
  torch::manual_seed(1);
  UNet network(8, 1);
  const PairBatch batch = StepBatch();
  LossConfig config;
  config.correspondence_weight = state.range(0) >= 0 ? 1.0 : 0.0;
  config.correspondence_points = std::max<int>(0, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    network->zero_grad();
    if (state.range(0) == -2) {  // the network alone
      const NetworkOutput out =
          network->forward(torch::cat({batch.source_images, batch.target_images}, 0));
      torch::Tensor sum = out.keypoint_logits.sum() + out.scores.sum();
      for (const torch::Tensor& map : out.encoder) sum = sum + map.sum();
      sum.backward();
    } else {
      PairLoss(network, batch, config, /*pose_loss=*/true).total.backward();
    }
  }
}
BENCHMARK(TrainStep)
    ->ArgNames({"correspondence_points"})
    ->Arg(-2)  // the network alone
    ->Arg(-1)  // the paper's losses
    ->Arg(0)   // and the correspondence loss at the keypoints
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0)
    ->UseRealTime();

}  // namespace
}  // namespace vtrb::localization::learned

BENCHMARK_MAIN();
