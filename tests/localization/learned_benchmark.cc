// Time of learned feature extraction on a 512x384 image (Google Benchmark), side by side: the
// paper's width m = 16 on the full image, and the shipped setting m = 8 on the image shrunk to
// 256x192; network, keypoints, scores and descriptors at the keypoints, as the extractor runs them.
// Weights are random (the time does not depend on them). LibTorch uses 2 threads.

#include <benchmark/benchmark.h>

#include "localization/learned/network.h"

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

}  // namespace
}  // namespace vtrb::localization::learned

BENCHMARK_MAIN();
