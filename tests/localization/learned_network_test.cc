#include <gtest/gtest.h>

#include <cmath>

#include "localization/learned/network.h"

namespace vtrb::localization::learned {
namespace {

namespace F = torch::nn::functional;

TEST(WindowKeypoints, PeakedWindowGivesThePeakPixel) {
  // A 32x48 logit map: 2 x 3 windows, each with one dominant pixel at a known place.
  torch::Tensor logits = torch::zeros({1, 1, 32, 48});
  const int peaks[6][2] = {{3, 5}, {20, 0}, {47, 15}, {5, 20}, {30, 31}, {40, 22}};  // u, v
  for (const auto& peak : peaks) logits[0][0][peak[1]][peak[0]] = 50.0;
  const torch::Tensor keypoints = WindowKeypoints(logits);
  ASSERT_EQ(keypoints.sizes(), (std::vector<int64_t>{1, 6, 2}));
  // Windows are row-major: (0,0) (0,1) (0,2) (1,0) (1,1) (1,2).
  const int order[6][2] = {{3, 5}, {20, 0}, {47, 15}, {5, 20}, {30, 31}, {40, 22}};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(keypoints[0][i][0].item<float>(), order[i][0], 1e-3) << "window " << i;
    EXPECT_NEAR(keypoints[0][i][1].item<float>(), order[i][1], 1e-3) << "window " << i;
  }
}

TEST(WindowKeypoints, FlatWindowGivesItsCentreAndTwoPeaksTheirMidpoint) {
  torch::Tensor logits = torch::zeros({1, 1, 16, 32});
  // Window 1 (u from 16): two equal peaks at (18, 2) and (24, 10).
  logits[0][0][2][18] = 40.0;
  logits[0][0][10][24] = 40.0;
  const torch::Tensor keypoints = WindowKeypoints(logits);
  EXPECT_NEAR(keypoints[0][0][0].item<float>(), 7.5, 1e-4);
  EXPECT_NEAR(keypoints[0][0][1].item<float>(), 7.5, 1e-4);
  EXPECT_NEAR(keypoints[0][1][0].item<float>(), 21.0, 1e-3);
  EXPECT_NEAR(keypoints[0][1][1].item<float>(), 6.0, 1e-3);
}

TEST(WindowKeypoints, ASmallerWindowSplitsEachWindowIntoFour) {
  // One 16x16 window with a peak in each of its four 8x8 quarters.
  torch::Tensor logits = torch::zeros({1, 1, 16, 16});
  const int peaks[4][2] = {{2, 3}, {13, 1}, {6, 9}, {15, 15}};  // u, v; quarters row-major
  for (const auto& peak : peaks) logits[0][0][peak[1]][peak[0]] = 50.0;
  const torch::Tensor keypoints = WindowKeypoints(logits, 8);
  ASSERT_EQ(keypoints.sizes(), (std::vector<int64_t>{1, 4, 2}));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(keypoints[0][i][0].item<float>(), peaks[i][0], 1e-3) << "quarter " << i;
    EXPECT_NEAR(keypoints[0][i][1].item<float>(), peaks[i][1], 1e-3) << "quarter " << i;
  }
  // The 16x16 window of the same logits: the four peaks' mean.
  const torch::Tensor one = WindowKeypoints(logits);
  EXPECT_NEAR(one[0][0][0].item<float>(), 9.0, 1e-3);
  EXPECT_NEAR(one[0][0][1].item<float>(), 7.0, 1e-3);
}

TEST(WindowKeypoints, IsDifferentiableInTheLogits) {
  torch::Tensor logits = torch::randn({1, 1, 16, 16}, torch::requires_grad());
  WindowKeypoints(logits).sum().backward();
  EXPECT_GT(logits.grad().abs().sum().item<float>(), 0.0f);
}

TEST(SampleAt, EqualsResizingTheCoarseMapThenReadingThePixel) {
  torch::manual_seed(3);
  const torch::Tensor coarse = torch::randn({1, 4, 6, 8});
  const torch::Tensor full = F::interpolate(coarse, F::InterpolateFuncOptions()
                                                        .size(std::vector<int64_t>{48, 64})
                                                        .mode(torch::kBilinear)
                                                        .align_corners(false));
  const torch::Tensor points =
      torch::tensor({{{0.0f, 0.0f}, {13.0f, 29.0f}, {63.0f, 47.0f}, {30.0f, 5.0f}}});
  const torch::Tensor sampled = SampleAt(coarse, points, 64, 48);
  for (int i = 0; i < 4; ++i) {
    const int u = static_cast<int>(points[0][i][0].item<float>());
    const int v = static_cast<int>(points[0][i][1].item<float>());
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(sampled[0][c][i].item<float>(), full[0][c][v][u].item<float>(), 1e-5);
    }
  }
}

TEST(ReferenceSampleAt, EqualsResizingToTheImageThenGridSampleNormalisedByWMinusOne) {
  // The paper's extraction, written out: the map resized to the image, then grid_sample (zero
  // padding) at 2u / (W - 1) - 1. Points include the first and last pixels, where its half-pixel
  // stretch reads past the border and blends with zeros.
  torch::manual_seed(5);
  const int width = 40, height = 24;
  for (const int divisor : {1, 4}) {
    const torch::Tensor map = torch::randn({2, 3, height / divisor, width / divisor});
    torch::Tensor points = torch::rand({2, 50, 2}) * torch::tensor({width - 1.0, height - 1.0});
    points.index_put_({0, 0}, torch::tensor({0.0, 0.0}));
    points.index_put_({0, 1}, torch::tensor({width - 1.0, height - 1.0}));
    points.index_put_({1, 0}, torch::tensor({0.2, height - 1.3}));
    const torch::Tensor full = F::interpolate(map, F::InterpolateFuncOptions()
                                                       .size(std::vector<int64_t>{height, width})
                                                       .mode(torch::kBilinear)
                                                       .align_corners(false));
    const torch::Tensor grid = torch::stack({points.select(-1, 0) * 2.0 / (width - 1) - 1.0,
                                             points.select(-1, 1) * 2.0 / (height - 1) - 1.0},
                                            -1)
                                   .unsqueeze(1);
    const torch::Tensor expected =
        F::grid_sample(full, grid,
                       F::GridSampleFuncOptions().mode(torch::kBilinear).align_corners(false))
            .squeeze(2);
    const torch::Tensor sampled = ReferenceSampleAt(map, points, width, height);
    ASSERT_EQ(sampled.sizes(), expected.sizes());
    EXPECT_LT((sampled - expected).abs().max().item<float>(), 1e-5) << divisor;
    // At the corner pixel the read is a quarter inside: three of its four taps are padding.
    EXPECT_NEAR(sampled[0][0][0].item<float>(), 0.25f * full[0][0][0][0].item<float>(), 1e-5);
  }
}

TEST(ReferenceNormalised, UnbiasedDeviationAndZerosForAConstantDescriptor) {
  const torch::Tensor d =
      torch::stack({torch::tensor({1.0f, 2.0f, 3.0f, 6.0f}), torch::full({4}, 7.0f)},
                   1)
          .unsqueeze(0);  // [1, 4, 2]
  const torch::Tensor n = ReferenceNormalised(d);
  // (x - 3) / sqrt(14 / 3) for the first; the constant one gives zeros, not NaN.
  const float s = std::sqrt(14.0f / 3.0f);
  EXPECT_NEAR(n[0][0][0].item<float>(), -2.0f / s, 1e-6);
  EXPECT_NEAR(n[0][3][0].item<float>(), 3.0f / s, 1e-6);
  EXPECT_EQ(n.select(2, 1).abs().max().item<float>(), 0.0f);
}

TEST(NormaliseDescriptors, ZeroMeanUnitDeviationSoSelfZnccIsOne) {
  const torch::Tensor d = NormaliseDescriptors(torch::rand({2, 31, 5}) * 7.0 + 3.0);
  EXPECT_LT(d.mean(1).abs().max().item<float>(), 1e-5);
  const torch::Tensor self_zncc = (d * d).sum(1) / 31.0;
  EXPECT_NEAR(self_zncc.min().item<float>(), 1.0, 1e-4);
  EXPECT_NEAR(self_zncc.max().item<float>(), 1.0, 1e-4);
}

TEST(GreyWorldBalanced, MakesTheChannelMeansEqualAndKeepsTheGreyAndTheBlack) {
  // A bluish image: random texture seen through channel gains 0.5, 0.8, 1.2 (R, G, B).
  torch::manual_seed(3);
  const torch::Tensor texture = torch::rand({1, 1, 24, 32}) * 0.6 + 0.1;
  const torch::Tensor tint = torch::tensor({0.5f, 0.8f, 1.2f}).view({1, 3, 1, 1});
  const torch::Tensor balanced = GreyWorldBalanced(texture * tint);
  const torch::Tensor means = balanced.mean({2, 3}).view({-1});
  const double grey = (texture * tint).mean().item<double>();  // the mean of the three means
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(means[c].item<double>(), grey, 1e-5) << "channel " << c;
  // With the tint taken out, every channel is the texture times one gain: the same image.
  const double gain = grey / texture.mean().item<double>();
  EXPECT_TRUE(torch::allclose(balanced, (texture * gain).expand({1, 3, 24, 32}), 1e-4, 1e-5));

  // A grey image is left as it is; a black one stays black (no division by zero).
  const torch::Tensor grey_image = texture.expand({1, 3, 24, 32});
  EXPECT_TRUE(torch::allclose(GreyWorldBalanced(grey_image), grey_image, 1e-5, 1e-6));
  EXPECT_EQ(GreyWorldBalanced(torch::zeros({1, 3, 8, 8})).abs().max().item<float>(), 0.0f);

  // Gains that would push a bright pixel past 1 are clipped there; images are balanced each on
  // its own.
  torch::Tensor two = torch::full({2, 3, 4, 4}, 0.5f);
  two[0][2].fill_(0.05f);  // image 0: a dim blue channel with one bright pixel, gained 4.6
  two[0][2][0][0] = 0.5f;
  const torch::Tensor out = GreyWorldBalanced(two);
  EXPECT_FLOAT_EQ(out.max().item<float>(), 1.0f);
  EXPECT_TRUE(torch::allclose(out[1], two[1]));
}

TEST(UNet, OutputShapesAndDescriptorLength) {
  UNet network(4);
  network->eval();
  torch::NoGradGuard no_grad;
  const NetworkOutput out = network->forward(torch::rand({2, 3, 64, 96}));
  EXPECT_EQ(out.keypoint_logits.sizes(), (std::vector<int64_t>{2, 1, 64, 96}));
  EXPECT_EQ(out.scores.sizes(), (std::vector<int64_t>{2, 1, 64, 96}));
  EXPECT_GT(out.scores.min().item<float>(), 0.0f);
  EXPECT_LT(out.scores.max().item<float>(), 1.0f);
  ASSERT_EQ(out.encoder.size(), 5u);
  EXPECT_EQ(out.encoder[4].sizes(), (std::vector<int64_t>{2, 64, 4, 6}));
  const torch::Tensor keypoints = WindowKeypoints(out.keypoint_logits);
  EXPECT_EQ(keypoints.size(1), 4 * 6);
  EXPECT_EQ(DescriptorsAt(out.encoder, keypoints, 96, 64).size(1), network->descriptor_size());
  EXPECT_EQ(network->descriptor_size(), 124);
}

}  // namespace
}  // namespace vtrb::localization::learned
