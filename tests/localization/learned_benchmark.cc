// Time of learned feature extraction on a 512x384 image (Google Benchmark), side by side: the
// paper's width m = 16 on the full image, and the shipped setting m = 8 on the image shrunk to
// 256x192; network, keypoints, scores and descriptors at the keypoints, as the extractor runs them.
// Weights are random (the time does not depend on them). LibTorch uses 2 threads. Then the
// localizer's refinement of one keyframe's pooled matches (match_refinement.h) with the shipped
// model: 7 window vertices x 192 keypoints at its half size, x 768 on the full image.

#include <benchmark/benchmark.h>

#include <random>

#include "localization/learned/learned_extractor.h"
#include "localization/learned/network.h"
#include "localization/matching/match_refinement.h"
#include "localization/stereo/stereo_features.h"

namespace vtrb::localization::learned {
namespace {

void Extract(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int divisor = static_cast<int>(state.range(1));
  torch::set_num_threads(2);
  torch::manual_seed(1);
  UNet network(width, divisor);
  network->eval();
  const torch::Tensor image = torch::rand({1, 3, 384, 512});
  for (auto _ : state) {
    torch::InferenceMode inference;
    torch::Tensor input = image;
    if (divisor > 1) {
      input = torch::nn::functional::avg_pool2d(
          input, torch::nn::functional::AvgPool2dFuncOptions(divisor));
    }
    const NetworkOutput out = network->forward(input);
    const torch::Tensor keypoints = WindowKeypoints(out.keypoint_logits);
    const torch::Tensor descriptors =
        DescriptorsAt(out.encoder, keypoints, 512 / divisor, 384 / divisor);
    const torch::Tensor scores = SampleAt(out.scores, keypoints, 512 / divisor, 384 / divisor);
    benchmark::DoNotOptimize(descriptors.data_ptr<float>());
    benchmark::DoNotOptimize(scores.data_ptr<float>());
  }
}
BENCHMARK(Extract)
    ->ArgNames({"m", "divisor"})
    ->Args({16, 1})
    ->Args({8, 1})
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

}  // namespace
}  // namespace vtrb::localization::learned

BENCHMARK_MAIN();
