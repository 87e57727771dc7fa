#include "localization/learned/torchscript_extractor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "robot/util/input_error.h"

#ifndef VTRB_TEST_DATA_DIR
#error "VTRB_TEST_DATA_DIR must name tests/data"
#endif

namespace vtrb::localization {
namespace {

const std::filesystem::path kData = std::filesystem::path(VTRB_TEST_DATA_DIR) / "torchscript";

/// The fixture's test image (tools/make_torchscript_fixture.py): pixel (x, y, c) =
/// (x 7 + y 13 + c 50) % 256.
robot::RgbImage FormulaImage(int width, int height) {
  robot::RgbImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) image.Row(y)[3 * x + c] = (x * 7 + y * 13 + c * 50) % 256;
    }
  }
  return image;
}

/// One keypoint of tiny_features_expected.txt.
struct Expected {
  float u, v, score;
  float descriptor[4];  // the first 4 values
};

/// tiny_features_expected.txt: the keypoints inside the image, in module order, and the channels.
std::vector<Expected> ReadExpected(int* channels) {
  std::ifstream in(kData / "tiny_features_expected.txt");
  std::size_t count = 0;
  in >> count >> *channels;
  std::vector<Expected> expected(count);
  for (Expected& e : expected) {
    in >> e.u >> e.v >> e.score >> e.descriptor[0] >> e.descriptor[1] >> e.descriptor[2] >>
        e.descriptor[3];
  }
  EXPECT_TRUE(in) << "cannot read " << kData / "tiny_features_expected.txt";
  return expected;
}

std::unique_ptr<FeatureExtractor> Tiny(int max_features = 1000) {
  return MakeTorchScriptExtractor(
      {.model = kData / "tiny_features.pt", .max_features = max_features});
}

TEST(TorchScriptExtractorTest, MatchesTheModulesOwnSampling) {
  int channels = 0;
  const std::vector<Expected> expected = ReadExpected(&channels);
  ASSERT_EQ(expected.size(), 48u);  // one per 8x8 cell; the module's two outside ones dropped
  const auto extractor = Tiny();
  EXPECT_EQ(extractor->name(), "torchscript");
  const Features features = extractor->Extract(FormulaImage(64, 48));
  EXPECT_EQ(features.kind, "torchscript");
  EXPECT_FALSE(features.field);
  ASSERT_EQ(features.size(), expected.size());
  ASSERT_EQ(features.scores.size(), expected.size());
  ASSERT_EQ(features.descriptors.rows, static_cast<int>(expected.size()));
  ASSERT_EQ(features.descriptors.cols, channels);
  ASSERT_EQ(features.descriptors.type(), CV_32F);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("keypoint " + std::to_string(i));
    EXPECT_NEAR(features.keypoints[i].x(), expected[i].u, 1e-4);
    EXPECT_NEAR(features.keypoints[i].y(), expected[i].v, 1e-4);
    EXPECT_NEAR(features.scores[i], expected[i].score, 1e-5);
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(features.descriptors.at<float>(static_cast<int>(i), c), expected[i].descriptor[c],
                  1e-4);
    }
    // Unit length: the L2 distance of two descriptors is sqrt(2 - 2 ZNCC).
    EXPECT_NEAR(cv::norm(features.descriptors.row(static_cast<int>(i))), 1.0, 1e-4);
  }
}

TEST(TorchScriptExtractorTest, MaxFeaturesKeepsTheBestScoredInModuleOrder) {
  int channels = 0;
  const std::vector<Expected> expected = ReadExpected(&channels);
  constexpr int kKept = 10;
  std::vector<std::size_t> best(expected.size());
  std::iota(best.begin(), best.end(), 0);
  std::sort(best.begin(), best.end(),
            [&](std::size_t a, std::size_t b) { return expected[a].score > expected[b].score; });
  best.resize(kKept);
  std::sort(best.begin(), best.end());

  const Features features = Tiny(kKept)->Extract(FormulaImage(64, 48));
  ASSERT_EQ(features.size(), static_cast<std::size_t>(kKept));
  for (int i = 0; i < kKept; ++i) {
    EXPECT_NEAR(features.keypoints[i].x(), expected[best[i]].u, 1e-4);
    EXPECT_NEAR(features.keypoints[i].y(), expected[best[i]].v, 1e-4);
    EXPECT_NEAR(features.scores[i], expected[best[i]].score, 1e-5);
  }
}

TEST(TorchScriptExtractorTest, MaskRemovesKeypoints) {
  cv::Mat mask(48, 64, CV_8U, cv::Scalar(0));
  mask.colRange(0, 32).setTo(255);  // the left half only
  const Features features = Tiny()->Extract(FormulaImage(64, 48), mask);
  EXPECT_EQ(features.size(), 24u);  // 4 of the 8 cells in each of the 6 rows
  EXPECT_EQ(features.descriptors.rows, 24);
  for (const Eigen::Vector2f& keypoint : features.keypoints) EXPECT_LT(keypoint.x(), 31.5f);

  const Features none = Tiny()->Extract(FormulaImage(64, 48), cv::Mat(48, 64, CV_8U, 0.0));
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.descriptors.rows, 0);
  EXPECT_EQ(none.descriptors.cols, 16);
  EXPECT_THROW(Tiny()->Extract(FormulaImage(64, 48), cv::Mat(10, 10, CV_8U)), InputError);
}

/// Expects `make` to throw an InputError whose message holds `part`.
template <typename Make>
void ExpectInputError(Make make, const std::string& part) {
  try {
    make();
    ADD_FAILURE() << "no InputError; expected one saying: " << part;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(part), std::string::npos)
        << error.what() << "\n  does not say: " << part;
  }
}

TEST(TorchScriptExtractorTest, BadModelsAndSettingsAreInputErrors) {
  const std::filesystem::path missing = kData / "missing.pt";
  ExpectInputError([&] { MakeTorchScriptExtractor({.model = missing}); },
                   "'" + missing.string() + "': no such file");

  const std::filesystem::path garbage =
      std::filesystem::temp_directory_path() / "vtrb_torchscript_garbage.pt";
  std::ofstream(garbage) << "not a TorchScript module";
  ExpectInputError([&] { MakeTorchScriptExtractor({.model = garbage}); },
                   "'" + garbage.string() + "': not a TorchScript module");
  std::filesystem::remove(garbage);

  const auto two = MakeTorchScriptExtractor({.model = kData / "bad_outputs.pt"});
  ExpectInputError([&] { two->Extract(FormulaImage(64, 48)); },
                   "bad_outputs.pt': forward must return a tuple of 3 tensors");

  // bad_keypoints.pt fails by the image's width.
  const auto bad = MakeTorchScriptExtractor({.model = kData / "bad_keypoints.pt"});
  ExpectInputError([&] { bad->Extract(FormulaImage(64, 48)); },
                   "bad_keypoints.pt': keypoints must be [1, 2, N] float32, got [1, 3, 4] float32");
  ExpectInputError([&] { bad->Extract(FormulaImage(32, 48)); }, "keypoints must be finite");
  ExpectInputError([&] { bad->Extract(FormulaImage(16, 48)); },
                   "bad_keypoints.pt': forward failed on a 16x48 image");

  ExpectInputError([&] { Tiny(0); }, "'max_features' must be >= 1");
}

}  // namespace
}  // namespace vtrb::localization
