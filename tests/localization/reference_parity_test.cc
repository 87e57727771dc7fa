// The learned extractor against the paper's reference code: tests/data/reference_unet holds a
// random-weight checkpoint of the reference UNet (first layer 4) and what the reference's own
// feature extraction returned for it on a stereo pair (tools/make_reference_fixtures.py).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>

#include "localization/features/extractor_factory.h"
#include "localization/learned/learned_extractor.h"
#include "localization/learned/model_file.h"
#include "localization/learned/reference_weights.h"
#include "localization/learned/torch_pickle.h"
#include "robot/util/input_error.h"
#include "tests/fresh_dir.h"

namespace vtrb::localization::learned {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(VTRB_TEST_DATA_DIR) / "reference_unet";

robot::RgbImage ImageOf(const torch::Tensor& pixels) {
  robot::RgbImage image(static_cast<int>(pixels.size(1)), static_cast<int>(pixels.size(0)));
  const torch::Tensor bytes = pixels.contiguous();
  std::copy_n(bytes.data_ptr<uint8_t>(), image.pixels.size(), image.pixels.begin());
  return image;
}

class ReferenceParity : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() { outputs_ = new auto(ReadTorchStateDict(kData / "outputs.pth")); }
  static void TearDownTestSuite() { delete outputs_; }
  /// The reference's outputs are float64 (tools/make_reference_fixtures.py), its images uint8.
  static const torch::Tensor& Output(const std::string& name) { return outputs_->at(name); }

 private:
  static inline std::map<std::string, torch::Tensor>* outputs_ = nullptr;
};

TEST_P(ReferenceParity, KeypointsScoresAndDescriptorsMatchTheReference) {
  const std::string side = GetParam();
  const torch::Tensor keypoints = Output(side + "_keypoints");      // [2, N]
  const torch::Tensor descriptors = Output(side + "_descriptors");  // [C, N]
  const torch::Tensor scores = Output(side + "_scores");            // [N]
  const auto extractor = MakeFeatureExtractor(
      {.kind = "learned", .max_features = 10000, .model = kData / "weights.pth"});
  const Features features = extractor->Extract(ImageOf(Output(side + "_image")), cv::Mat());

  const int count = static_cast<int>(keypoints.size(1));
  const int channels = static_cast<int>(descriptors.size(0));
  ASSERT_EQ(count, 16 * 12);  // one per 16x16 window of 256x192
  ASSERT_EQ(features.size(), static_cast<std::size_t>(count));
  ASSERT_EQ(features.descriptors.cols, channels);
  ASSERT_EQ(channels, 31 * 4);
  // The extractor scales the reference's descriptors (unit deviation) to unit length.
  const float scale = std::sqrt(static_cast<float>(channels - 1));
  double worst_point = 0, worst_score = 0, worst_descriptor = 0;
  for (int i = 0; i < count; ++i) {
    worst_point = std::max<double>(
        worst_point, std::abs(features.keypoints[i].x() - keypoints[0][i].item<double>()));
    worst_point = std::max<double>(
        worst_point, std::abs(features.keypoints[i].y() - keypoints[1][i].item<double>()));
    worst_score =
        std::max<double>(worst_score, std::abs(features.scores[i] - scores[i].item<double>()));
    for (int c = 0; c < channels; ++c) {
      worst_descriptor =
          std::max<double>(worst_descriptor, std::abs(features.descriptors.at<float>(i, c) * scale -
                                                      descriptors[c][i].item<double>()));
    }
  }
  std::printf("%s: worst keypoint %.2e px, score %.2e, descriptor %.2e\n", side.c_str(),
              worst_point, worst_score, worst_descriptor);
  EXPECT_LT(worst_point, 0.01);
  EXPECT_LT(worst_score, 1e-4);
  EXPECT_LT(worst_descriptor, 1e-4);
  // Ours carry the reference's quirk: scores through two sigmoids lie in (0.5, 0.731).
  const auto [low, high] = std::minmax_element(features.scores.begin(), features.scores.end());
  EXPECT_GT(*low, 0.5f);
  EXPECT_LT(*high, 0.7311f);
  // Keypoints leave their windows' centres (the fixture's heads are scaled so that they do: an
  // extractor that ignored the logits would fail above).
  double farthest = 0;
  for (int i = 0; i < count; ++i) {
    const double centre = i % 16 * 16 + 7.5;
    farthest = std::max<double>(farthest, std::abs(features.keypoints[i].x() - centre));
  }
  EXPECT_GT(farthest, 1.0);
}

INSTANTIATE_TEST_SUITE_P(StereoPair, ReferenceParity, ::testing::Values("left", "right"));

TEST_F(ReferenceParity, ExportedWeightsRunAsTorchScriptFeaturesWithTheSameFeatures) {
  const fs::path dir = testing::FreshDir("reference_export");
  ExportLearnedModel(kData / "weights.pth", dir / "exported.pt");
  const robot::RgbImage image = ImageOf(Output("left_image"));
  const Features learned =
      MakeFeatureExtractor(
          {.kind = "learned", .max_features = 10000, .model = kData / "weights.pth"})
          ->Extract(image);
  const Features scripted =
      MakeFeatureExtractor(
          {.kind = "torchscript", .max_features = 10000, .model = dir / "exported.pt"})
          ->Extract(image);
  ASSERT_EQ(scripted.size(), learned.size());
  EXPECT_EQ(scripted.kind, "torchscript");
  for (std::size_t i = 0; i < learned.size(); ++i) {
    EXPECT_LT((scripted.keypoints[i] - learned.keypoints[i]).norm(), 1e-4) << i;
  }
  EXPECT_LT(cv::norm(scripted.descriptors, learned.descriptors, cv::NORM_INF), 1e-4);
}

/// Writes `dict` as Python's torch.save writes a state dict (LibTorch's pickler, zip format).
void SaveStateDict(const std::map<std::string, torch::Tensor>& dict, const fs::path& path) {
  c10::Dict<std::string, torch::Tensor> out;
  for (const auto& [name, tensor] : dict) out.insert(name, tensor);
  const std::vector<char> bytes = torch::pickle_save(out);
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string ErrorOf(const fs::path& path) {
  try {
    LoadModel(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

class ReferenceWidth : public ::testing::TestWithParam<int> {};

// At the paper's first layers (16 and 32, the published files') and a small one.
TEST_P(ReferenceWidth, StateDictRoundTripsThroughTheReferenceLayout) {
  torch::manual_seed(3);
  UNet network(GetParam());
  network->train();
  {
    torch::NoGradGuard no_grad;
    network->forward(torch::rand({2, 3, 32, 32}));
  }
  network->eval();
  const fs::path dir =
      testing::FreshDir("reference_weights_round_trip_" + std::to_string(GetParam()));
  std::map<std::string, torch::Tensor> dict = ReferenceStateDict(network);
  // A DataParallel prefix is dropped.
  std::map<std::string, torch::Tensor> prefixed;
  for (const auto& [name, tensor] : dict) prefixed["module." + name] = tensor;
  SaveStateDict(prefixed, dir / "round_trip.pth");

  UNet loaded = LoadModel(dir / "round_trip.pth");
  EXPECT_EQ(loaded->width(), GetParam());
  torch::NoGradGuard no_grad;
  const torch::Tensor image = torch::rand({1, 3, 32, 48});
  const NetworkOutput a = network->forward(image);
  const NetworkOutput b = loaded->forward(image);
  EXPECT_LT((a.keypoint_logits - b.keypoint_logits).abs().max().item<float>(), 1e-5);
  EXPECT_LT((a.scores - b.scores).abs().max().item<float>(), 1e-6);
  for (int i = 0; i < 5; ++i) {
    EXPECT_LT((a.encoder[i] - b.encoder[i]).abs().max().item<float>(), 1e-5) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(FirstLayer, ReferenceWidth, ::testing::Values(4, 16, 32));

TEST(ReferenceWeights, AFileOfAnotherShapeNamesWhatDiffers) {
  torch::manual_seed(3);
  UNet network(4);
  const std::map<std::string, torch::Tensor> good = ReferenceStateDict(network);
  const fs::path dir = testing::FreshDir("reference_weights_errors");

  auto missing = good;
  missing.erase("up2_score.conv.double_conv.3.weight");
  SaveStateDict(missing, dir / "missing.pth");
  EXPECT_NE(
      ErrorOf(dir / "missing.pth").find("tensor 'up2_score.conv.double_conv.3.weight' is missing"),
      std::string::npos)
      << ErrorOf(dir / "missing.pth");

  auto reshaped = good;
  reshaped["down3.maxpool_conv.1.double_conv.1.running_var"] = torch::ones({5});
  SaveStateDict(reshaped, dir / "reshaped.pth");
  const std::string shape = ErrorOf(dir / "reshaped.pth");
  EXPECT_NE(shape.find("'down3.maxpool_conv.1.double_conv.1.running_var' has shape [5], the "
                       "network needs [32]"),
            std::string::npos)
      << shape;
  EXPECT_NE(shape.find("reshaped.pth"), std::string::npos) << shape;

  auto extra = good;
  extra["up5_pts.conv.weight"] = torch::ones({1});
  SaveStateDict(extra, dir / "extra.pth");
  EXPECT_NE(ErrorOf(dir / "extra.pth").find("unexpected tensor 'up5_pts.conv.weight'"),
            std::string::npos);

  // A first layer of 256 and nothing else is refused from the names alone, before a network of
  // that width is built.
  SaveStateDict({{"inc.double_conv.0.weight", torch::ones({256, 3, 3, 3})}}, dir / "wide.pth");
  const std::string wide = ErrorOf(dir / "wide.pth");
  EXPECT_NE(wide.find("first layer 256): tensor '"), std::string::npos) << wide;
  EXPECT_NE(wide.find("' is missing"), std::string::npos) << wide;

  SaveStateDict({{"conv.weight", torch::ones({4, 3, 3, 3})}}, dir / "other.pth");
  EXPECT_NE(ErrorOf(dir / "other.pth").find("not the paper's UNet"), std::string::npos)
      << ErrorOf(dir / "other.pth");
}

TEST(ReferenceWeights, WeightsThatGiveNonFiniteKeypointsAreAnInputError) {
  torch::manual_seed(3);
  UNet network(4);
  std::map<std::string, torch::Tensor> dict = ReferenceStateDict(network);
  dict["outc_pts.conv.bias"] = torch::full({1}, std::numeric_limits<float>::quiet_NaN());
  const fs::path dir = testing::FreshDir("reference_weights_nan");
  SaveStateDict(dict, dir / "nan.pth");
  const auto extractor = MakeFeatureExtractor({.kind = "learned", .model = dir / "nan.pth"});
  robot::RgbImage image(64, 48);
  try {
    extractor->Extract(image);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("not finite"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("nan.pth"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vtrb::localization::learned
