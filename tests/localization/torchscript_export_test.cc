#include "localization/learned/torchscript_export.h"

#include <gtest/gtest.h>
#include <torch/script.h>

#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "localization/learned/model_file.h"

namespace vtrb::localization::learned {
namespace {

namespace F = torch::nn::functional;
namespace fs = std::filesystem;

/// A seeded network with non-trivial batch-normalisation statistics (a few training-mode forwards),
/// in evaluation mode.
UNet TrainedLookingNetwork(int width, int input_divisor) {
  torch::manual_seed(7 + input_divisor);
  UNet network(width, input_divisor);
  network->train();
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 3; ++i) network->forward(torch::rand({2, 3, 32, 32}));
  network->eval();
  return network;
}

/// The largest absolute difference between `a` and `b` (same shapes).
float MaxDifference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<float>();
}

struct Outputs {
  torch::Tensor keypoints;    // [1, 2, N]
  torch::Tensor descriptors;  // [1, C, H, W]
  torch::Tensor scores;       // [1, 1, H, W]
};

/// What the module must give for `image` ([1, 3, H, W]), from the C++ network as the bench's
/// extractor runs it: the image avg-pooled by the input divisor d, keypoints mapped back to the
/// image's pixels, the encoder maps resized straight to H x W (the extractor samples them at
/// network pixel (u - (d - 1) / 2) / d, which is the same place) and the score map resized.
Outputs Expected(UNet& network, const torch::Tensor& image) {
  torch::NoGradGuard no_grad;
  const int d = network->input_divisor();
  const int height = static_cast<int>(image.size(2));
  const int width = static_cast<int>(image.size(3));
  const torch::Tensor input = d > 1 ? F::avg_pool2d(image, F::AvgPool2dFuncOptions(d)) : image;
  const NetworkOutput out = network->forward(input);
  Outputs expected;
  expected.keypoints = WindowKeypoints(out.keypoint_logits).permute({0, 2, 1}) * d + 0.5 * (d - 1);
  expected.descriptors = DenseDescriptors(out.encoder, width, height);
  expected.scores = d > 1
                        ? F::interpolate(out.scores, F::InterpolateFuncOptions()
                                                         .size(std::vector<int64_t>{height, width})
                                                         .mode(torch::kBilinear)
                                                         .align_corners(false))
                        : out.scores;
  return expected;
}

/// Exports `network`, loads the file back and runs it on `image` as VT&R3 does (no NoGradGuard),
/// checking that forward returns three float32 tensors without autograd history.
Outputs RunExported(UNet& network, const torch::Tensor& image, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vtrb_torchscript_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  ExportTorchScript(network, dir / "features.pt");
  // Written atomically: no temporary file left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);

  torch::jit::Module module = torch::jit::load((dir / "features.pt").string());
  EXPECT_EQ(module.attr("width").toInt(), network->width());
  EXPECT_EQ(module.attr("input_divisor").toInt(), network->input_divisor());
  module.eval();  // as a caller may; the module is always in evaluation mode
  const auto elements = module.forward({image}).toTuple()->elements();
  EXPECT_EQ(elements.size(), 3u);
  Outputs outputs{elements.at(0).toTensor(), elements.at(1).toTensor(), elements.at(2).toTensor()};
  for (const torch::Tensor& t : {outputs.keypoints, outputs.descriptors, outputs.scores}) {
    EXPECT_EQ(t.scalar_type(), torch::kFloat32);
    EXPECT_FALSE(t.requires_grad());
  }
  fs::remove_all(dir);
  return outputs;
}

/// The exported module's outputs have VT&R3's shapes for an image of `width` x `height` and
/// match the network's within 1e-5.
void ExpectSameAsNetwork(UNet& network, int width, int height, const std::string& name) {
  torch::manual_seed(3);
  const torch::Tensor image = torch::rand({1, 3, height, width});
  const Outputs expected = Expected(network, image);
  const Outputs actual = RunExported(network, image, name);

  const int64_t side = kWindow * network->input_divisor();
  const int64_t keypoints = (width / side) * (height / side);
  EXPECT_EQ(actual.keypoints.sizes(), (std::vector<int64_t>{1, 2, keypoints}));
  EXPECT_EQ(actual.descriptors.sizes(),
            (std::vector<int64_t>{1, network->descriptor_size(), height, width}));
  EXPECT_EQ(actual.scores.sizes(), (std::vector<int64_t>{1, 1, height, width}));
  EXPECT_LT(MaxDifference(actual.keypoints, expected.keypoints), 1e-5);
  EXPECT_LT(MaxDifference(actual.descriptors, expected.descriptors), 1e-5);
  EXPECT_LT(MaxDifference(actual.scores, expected.scores), 1e-5);
  EXPECT_GT(actual.scores.min().item<float>(), 0.0f);
  EXPECT_LT(actual.scores.max().item<float>(), 1.0f);
}

TEST(TorchScriptExport, MatchesTheNetworkAtFullSize) {
  UNet network = TrainedLookingNetwork(4, 1);
  ExpectSameAsNetwork(network, 64, 48, "full");
}

TEST(TorchScriptExport, MatchesTheNetworkAtHalfSizeInTheInputImagesPixels) {
  UNet network = TrainedLookingNetwork(4, 2);
  ExpectSameAsNetwork(network, 128, 96, "half");
}

TEST(TorchScriptExport, DenseDescriptorsAreTheEncoderMapsResizedToTheImage) {
  // Image pixel u is the half-size encoder maps' point (u - 1/2) / 2; the dense map holds their
  // bilinear resize at every pixel centre, borders included.
  UNet network = TrainedLookingNetwork(4, 2);
  torch::manual_seed(5);
  const torch::Tensor image = torch::rand({1, 3, 96, 128});
  const Outputs actual = RunExported(network, image, "per_pixel");
  torch::NoGradGuard no_grad;
  const NetworkOutput out = network->forward(F::avg_pool2d(image, F::AvgPool2dFuncOptions(2)));
  const std::vector<torch::Tensor> grid =
      torch::meshgrid({torch::arange(96.0), torch::arange(128.0)}, "ij");  // v, u; row-major
  const torch::Tensor pixels = torch::stack({grid[1], grid[0]}, -1).reshape({1, -1, 2});
  const torch::Tensor extractor = DescriptorsAt(out.encoder, (pixels - 0.5) / 2.0, 64, 48);
  const torch::Tensor dense =
      NormaliseDescriptors(actual.descriptors.reshape({1, network->descriptor_size(), -1}));
  EXPECT_LT(MaxDifference(dense, extractor), 1e-4);
}

TEST(TorchScriptExport, RejectsImageSidesThatAreNotMultiplesOfTheWindow) {
  UNet network = TrainedLookingNetwork(4, 2);
  const fs::path path = fs::temp_directory_path() / "vtrb_torchscript_sides.pt";
  ExportTorchScript(network, path);
  torch::jit::Module module = torch::jit::load(path.string());
  fs::remove(path);
  // 48 rows are three windows at full size but one and a half at half size.
  EXPECT_THROW(module.forward({torch::rand({1, 3, 48, 64})}), std::exception);
}

TEST(TorchScriptExport, ShippedModelMatches) {
  // The committed model (tests/data/../../localization/...), not DefaultLearnedModel(): a build
  // may name another.
  UNet network = LoadModel(fs::path(VTRB_TEST_DATA_DIR) / ".." / ".." / "localization" / "learned" /
                           "model" / "unet_m8.pt");
  ASSERT_EQ(network->width(), 8);
  ASSERT_EQ(network->input_divisor(), 2);
  ExpectSameAsNetwork(network, 128, 96, "shipped");
}

}  // namespace
}  // namespace vtrb::localization::learned
