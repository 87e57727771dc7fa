// Time of learned feature extraction on a 512x384 image (Google Benchmark), side by side, through
// the extractor that `features: learned` runs (network, keypoints, scores and descriptors at the
// best 1000 keypoints): the paper's published widths m = 16 and 32 on the full image, and the
// shipped setting m = 8 on the image shrunk to 256x192. Weights are random (the time does not
// depend on them). LibTorch uses 2 threads. Then the localizer's refinement of one keyframe's
// pooled matches (match_refinement.h) with the shipped model: 7 window vertices x 192 keypoints
// at its half size, x 768 on the full image.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "localization/learned/learned_extractor.h"
#include "localization/learned/model_file.h"
#include "localization/learned/network.h"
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

}  // namespace
}  // namespace vtrb::localization::learned

BENCHMARK_MAIN();
