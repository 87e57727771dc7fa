#include "localization/features/extractor_factory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// A colourful textured image: smoothed random noise per channel, scaled by `brightness`.
robot::RgbImage TexturedImage(double brightness) {
  cv::Mat noise(384, 512, CV_8UC3);
  cv::RNG rng(99);
  rng.fill(noise, cv::RNG::UNIFORM, 40, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.0);
  robot::RgbImage image(512, 384);
  for (int row = 0; row < 384; ++row) {
    for (int col = 0; col < 512; ++col) {
      for (int c = 0; c < 3; ++c) {
        image.Row(row)[3 * col + c] =
            cv::saturate_cast<std::uint8_t>(brightness * noise.at<cv::Vec3b>(row, col)[c]);
      }
    }
  }
  return image;
}

class ExtractorTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ExtractorTest, GivesSubPixelKeypointsWithScoresAndDescriptors) {
  const auto extractor = MakeFeatureExtractor({.kind = GetParam(), .max_features = 500});
  EXPECT_EQ(extractor->name(), GetParam());
  const Features features = extractor->Extract(TexturedImage(1.0));
  EXPECT_EQ(features.kind, GetParam());
  EXPECT_GT(features.size(), 200u);
  EXPECT_LE(features.size(), 500u);
  EXPECT_EQ(features.scores.size(), features.size());
  EXPECT_EQ(features.descriptors.rows, static_cast<int>(features.size()));
  if (std::string(GetParam()) == "sift") {
    EXPECT_EQ(features.descriptors.type(), CV_32F);
    EXPECT_EQ(features.descriptors.cols, 128);
  } else {
    EXPECT_EQ(features.descriptors.type(), CV_8U);
    EXPECT_EQ(features.descriptors.cols, 32);
  }
  // Keypoints inside the image, most of them off the pixel grid; scores positive.
  int off_grid = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const Eigen::Vector2f& p = features.keypoints[i];
    EXPECT_TRUE(p.x() >= 0 && p.y() >= 0 && p.x() < 512 && p.y() < 384);
    EXPECT_GT(features.scores[i], 0.0f);
    off_grid += std::abs(p.x() - std::round(p.x())) > 0.01f;
  }
  EXPECT_GT(off_grid, 0.5 * features.size());
}

TEST_P(ExtractorTest, ColourConstantInputFindsFeaturesToo) {
  const auto extractor = MakeFeatureExtractor({.kind = GetParam(),
                                               .max_features = 500,
                                               .colour_constant = true,
                                               .colour_constant_gain = 300});
  EXPECT_GT(extractor->Extract(TexturedImage(1.0)).size(), 100u);
}

TEST_P(ExtractorTest, AMaskKeepsKeypointsInsideItAndSpendsTheBudgetThere) {
  // Few features, so that the budget binds; without the mask most fall outside it.
  const auto extractor = MakeFeatureExtractor({.kind = GetParam(), .max_features = 100});
  const robot::RgbImage image = TexturedImage(1.0);
  const Features all = extractor->Extract(image);
  ASSERT_GE(all.size(), 80u);  // ORB shares the budget among pyramid levels: a few short
  ASSERT_LE(all.size(), 100u);
  const auto in_right_half = [](const Features& f) {
    return std::ranges::count_if(f.keypoints,
                                 [](const auto& p) { return std::lround(p.x()) >= 256; });
  };
  EXPECT_LT(in_right_half(all), 0.75 * all.size());

  cv::Mat mask(384, 512, CV_8UC1, cv::Scalar(0));
  mask.colRange(256, 512).setTo(255);
  const Features masked = extractor->Extract(image, mask);
  // The budget is spent in the right half: as many keypoints as without the mask, all there.
  EXPECT_GE(masked.size(), 0.9 * all.size());
  EXPECT_LE(masked.size(), 100u);
  EXPECT_EQ(masked.descriptors.rows, static_cast<int>(masked.size()));
  EXPECT_EQ(in_right_half(masked), static_cast<long>(masked.size()));
  for (const Eigen::Vector2f& p : masked.keypoints) {
    EXPECT_GT(mask.at<std::uint8_t>(std::lround(p.y()), std::lround(p.x())), 0) << p.transpose();
  }
  // A mask that allows everything gives the unmasked keypoints.
  EXPECT_EQ(extractor->Extract(image, cv::Mat(384, 512, CV_8UC1, cv::Scalar(255))).keypoints,
            all.keypoints);
}

TEST_P(ExtractorTest, AMaskOfTheWrongSizeOrTypeIsAnError) {
  const auto extractor = MakeFeatureExtractor({.kind = GetParam()});
  const robot::RgbImage image = TexturedImage(1.0);
  EXPECT_THROW(extractor->Extract(image, cv::Mat(384, 256, CV_8UC1, cv::Scalar(255))), InputError);
  EXPECT_THROW(extractor->Extract(image, cv::Mat(384, 512, CV_32FC1, cv::Scalar(1))), InputError);
}

INSTANTIATE_TEST_SUITE_P(Kinds, ExtractorTest, ::testing::Values("sift", "orb"));

TEST(ColourConstantImage, IsUnchangedByTheLightsBrightness) {
  // Halving every channel (dimmer light) leaves the log-chromaticity image unchanged up to
  // 8-bit rounding.
  const cv::Mat bright = ColourConstantImage(TexturedImage(1.0), 0.48);
  const cv::Mat dim = ColourConstantImage(TexturedImage(0.5), 0.48);
  cv::Mat difference;
  cv::absdiff(bright, dim, difference);
  EXPECT_LT(cv::mean(difference)[0], 2.0);
  // The grey image changes a lot.
  cv::absdiff(GreyImage(TexturedImage(1.0)), GreyImage(TexturedImage(0.5)), difference);
  EXPECT_GT(cv::mean(difference)[0], 30.0);
}

TEST(ColourConstantImage, GreyPixelsMapToMidGrey) {
  robot::RgbImage image(4, 2);
  std::fill(image.pixels.begin(), image.pixels.end(), 90);
  const cv::Mat out = ColourConstantImage(image, 0.48);
  EXPECT_EQ(out.at<std::uint8_t>(1, 3), 128);
}

TEST(MakeFeatureExtractor, RejectsBadSettingsNamingTheField) {
  auto message_of = [](const FeatureExtractorConfig& config) {
    try {
      MakeFeatureExtractor(config);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of({.kind = "surf"}).find("kind"), std::string::npos);
  EXPECT_NE(message_of({.kind = "learned", .model = "/nonexistent/model.pt"})
                .find("/nonexistent/model.pt"),
            std::string::npos);
  EXPECT_NE(message_of({.max_features = 0}).find("max_features"), std::string::npos);
  EXPECT_NE(message_of({.colour_constant_alpha = 1.5}).find("colour_constant_alpha"),
            std::string::npos);
  FeatureExtractorConfig orb{.kind = "orb"};
  orb.orb.scale_factor = 1.0;
  EXPECT_NE(message_of(orb).find("orb.scale_factor"), std::string::npos);
}

}  // namespace
}  // namespace vtrb::localization
