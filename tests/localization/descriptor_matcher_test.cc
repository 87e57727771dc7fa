#include "localization/matching/descriptor_matcher.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "localization/features/extractor_factory.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// A grey image of smoothed random blobs, shifted by (shift_u, shift_v) pixels: a scene point at
/// (u, v) in the base image is at (u + shift_u, v + shift_v) in the shifted one.
robot::RgbImage BlobImage(int shift_u, int shift_v) {
  const int width = 512;
  const int height = 384;
  cv::Mat big(height + 64, width + 64, CV_8UC1);
  cv::RNG rng(777);
  rng.fill(big, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(big, big, cv::Size(0, 0), 2.0);
  cv::normalize(big, big, 0, 255, cv::NORM_MINMAX);
  robot::RgbImage image(width, height);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const std::uint8_t g = big.at<std::uint8_t>(row + 32 - shift_v, col + 32 - shift_u);
      std::fill_n(image.Row(row) + 3 * col, 3, g);
    }
  }
  return image;
}

class DescriptorMatcherTest : public ::testing::TestWithParam<const char*> {};

TEST_P(DescriptorMatcherTest, MatchesFollowAKnownImageShift) {
  const int shift_u = 7;
  const int shift_v = -4;
  const auto extractor = MakeFeatureExtractor({.kind = GetParam(), .max_features = 800});
  const Features base = extractor->Extract(BlobImage(0, 0));
  const Features shifted = extractor->Extract(BlobImage(shift_u, shift_v));
  const DescriptorMatcher matcher({});
  const Matches matches = matcher.Match(shifted, base);
  ASSERT_GT(matches.size(), 150u) << GetParam();

  // Nearly all matches move by the shift (keypoints of coarse octaves move by up to a pixel
  // more, as the shift changes the phase of the downsampled grid).
  const Eigen::Vector2f shift(shift_u, shift_v);
  auto consistent = [&](const Matches& found) {
    int count = 0;
    for (const Match& match : found) {
      const Eigen::Vector2f motion = shifted.keypoints[match.query] - base.keypoints[match.train];
      count += (motion - shift).norm() < 1.5f;
    }
    return count;
  };
  EXPECT_GT(consistent(matches), 0.9 * matches.size()) << GetParam();

  // Mutual check: no train feature is used twice.
  std::vector<int> used(base.size(), 0);
  for (const Match& match : matches) EXPECT_EQ(++used[match.train], 1);

  // Guided by a prediction 3 px off the truth with a 6 px radius: still the shift; with a wrong
  // prediction (30 px off) nothing consistent is found.
  std::vector<std::optional<Eigen::Vector2f>> predicted(base.size());
  std::vector<std::optional<Eigen::Vector2f>> wrong(base.size());
  for (std::size_t j = 0; j < base.size(); ++j) {
    predicted[j] = base.keypoints[j] + shift + Eigen::Vector2f(3, 0);
    wrong[j] = base.keypoints[j] + shift + Eigen::Vector2f(30, 0);
  }
  const Matches guided = matcher.MatchGuided(shifted, base, predicted, 6.0);
  ASSERT_GT(guided.size(), 150u);
  EXPECT_GT(consistent(guided), 0.9 * guided.size()) << GetParam();
  EXPECT_GE(guided.size(), matches.size()) << "a smaller search keeps more unambiguous matches";
  EXPECT_EQ(consistent(matcher.MatchGuided(shifted, base, wrong, 6.0)), 0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, DescriptorMatcherTest, ::testing::Values("sift", "orb"));

TEST(DescriptorMatcher, RatioTestDropsAmbiguousMatches) {
  // Query 0 is equally near train 0 and 1: ambiguous; query 1 is clearly train 2's.
  Features query;
  query.keypoints = {{0, 0}, {1, 1}};
  query.descriptors = (cv::Mat_<float>(2, 2) << 0, 0, 10, 10);
  Features train;
  train.keypoints = {{0, 0}, {1, 1}, {2, 2}};
  train.descriptors = (cv::Mat_<float>(3, 2) << 1, 0, -1, 0, 10, 10.5);
  const Matches matches = DescriptorMatcher({.ratio = 0.8}).Match(query, train);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].query, 1);
  EXPECT_EQ(matches[0].train, 2);
  EXPECT_FLOAT_EQ(matches[0].distance, 0.5f);
}

TEST(MatcherConfigFor, LearnedDescriptorsSkipTheRatioTest) {
  EXPECT_DOUBLE_EQ(MatcherConfigFor("sift").ratio, 0.8);
  EXPECT_DOUBLE_EQ(MatcherConfigFor("orb").ratio, 0.8);
  EXPECT_DOUBLE_EQ(MatcherConfigFor("learned").ratio, 1.0);
  EXPECT_TRUE(MatcherConfigFor("learned").mutual);
  // With it, a query equally near two train features keeps one of them.
  Features query;
  query.keypoints = {{0, 0}};
  query.descriptors = (cv::Mat_<float>(1, 2) << 0, 0);
  Features train;
  train.keypoints = {{0, 0}, {1, 1}};
  train.descriptors = (cv::Mat_<float>(2, 2) << 1, 0, -1, 0.01f);
  EXPECT_EQ(DescriptorMatcher(MatcherConfigFor("learned")).Match(query, train).size(), 1u);
  EXPECT_TRUE(DescriptorMatcher(MatcherConfigFor("sift")).Match(query, train).empty());
}

TEST(DescriptorMatcher, HammingDistanceForBinaryDescriptors) {
  Features query;
  query.keypoints = {{0, 0}};
  query.descriptors = cv::Mat(1, 32, CV_8U, cv::Scalar(0));
  Features train;
  train.keypoints = {{0, 0}, {1, 1}};
  train.descriptors = cv::Mat(2, 32, CV_8U, cv::Scalar(0xFF));
  train.descriptors.at<std::uint8_t>(0, 0) = 0;  // 248 bits differ; the other row 256
  const Matches matches = DescriptorMatcher({.ratio = 1.0}).Match(query, train);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].train, 0);
  EXPECT_FLOAT_EQ(matches[0].distance, 248.f);
}

TEST(DescriptorMatcher, RejectsBadInput) {
  EXPECT_THROW(DescriptorMatcher({.ratio = 1.5}), InputError);
  Features a;
  a.keypoints = {{0, 0}};
  a.descriptors = cv::Mat(1, 32, CV_8U, cv::Scalar(0));
  Features b;
  b.keypoints = {{0, 0}};
  b.descriptors = cv::Mat(1, 128, CV_32F, cv::Scalar(0));
  EXPECT_THROW(DescriptorMatcher({}).Match(a, b), InputError);
}

}  // namespace
}  // namespace vtrb::localization
