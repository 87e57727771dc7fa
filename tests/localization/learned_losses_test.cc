#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "localization/learned/losses.h"

namespace vtrb::localization::learned {
namespace {

torch::Tensor ToTensor(const Eigen::Matrix4d& T) {
  torch::Tensor t = torch::zeros({4, 4}, torch::kFloat64);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) t[r][c] = T(r, c);
  }
  return t;
}

Eigen::Matrix4d KnownPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.8, -0.4, 0.15);
  return T.matrix();
}

TEST(ProjectToCrop, UsesThePinholeModelAndEachPairsCropOrigin) {
  StereoIntrinsics intrinsics{.fu = 100.0, .fv = 80.0, .cu = 50.0, .cv = 40.0};
  // Two pairs with the same points and different crops.
  const torch::Tensor one = torch::tensor({{1.0f, -0.5f, 4.0f}, {0.0f, 0.0f, -2.0f}});
  const torch::Tensor points = torch::stack({one, one});
  const torch::Tensor origin = torch::tensor({{10.0f, 5.0f}, {0.0f, 20.0f}});
  const torch::Tensor pixels = ProjectToCrop(points, intrinsics, origin);
  ASSERT_EQ(pixels.sizes(), (std::vector<int64_t>{2, 2, 2}));
  for (int b = 0; b < 2; ++b) {
    EXPECT_NEAR(pixels[b][0][0].item<float>(), 100.0 * 0.25 + 50.0 - origin[b][0].item<float>(),
                1e-4);
    EXPECT_NEAR(pixels[b][0][1].item<float>(), 80.0 * -0.125 + 40.0 - origin[b][1].item<float>(),
                1e-4);
    // Behind the camera: far outside any crop.
    EXPECT_LT(pixels[b][1][0].item<float>(), -1e5);
    EXPECT_LT(pixels[b][1][1].item<float>(), -1e5);
  }
}

TEST(ShrunkIntrinsics, PutsABlocksCentreOnItsShrunkPixel) {
  const StereoIntrinsics full{.fu = 388.4, .fv = 388.4, .cu = 255.5, .cv = 191.5};
  // A point that projects to the full image's (101.5, 51.5), the centre of the 2x2 block of
  // pixels 101-102, 51-52: shrunk pixel (50.75, 25.75) = the block's centre at half size.
  const double z = 7.0;
  const torch::Tensor point = torch::tensor({{{float((101.5 - full.cu) * z / full.fu),
                                               float((51.5 - full.cv) * z / full.fv), float(z)}}});
  const torch::Tensor at_half =
      ProjectToCrop(point, ShrunkIntrinsics(full, 2), torch::zeros({1, 2}));
  EXPECT_NEAR(at_half[0][0][0].item<float>(), (101.5 - 0.5) / 2.0, 1e-3);
  EXPECT_NEAR(at_half[0][0][1].item<float>(), (51.5 - 0.5) / 2.0, 1e-3);
  const torch::Tensor at_full =
      ProjectToCrop(point, ShrunkIntrinsics(full, 1), torch::zeros({1, 2}));
  EXPECT_NEAR(at_full[0][0][0].item<float>(), 101.5, 1e-3);
  EXPECT_NEAR(at_full[0][0][1].item<float>(), 51.5, 1e-3);
}

TEST(CameraMotion, MapsSourceCameraPointsIntoTheTargetCamera) {
  // Against Eigen: p_target_camera = T_camera_vehicle T_target_source T_vehicle_camera p.
  Eigen::Isometry3d T_vehicle_camera = Eigen::Isometry3d::Identity();
  T_vehicle_camera.linear() = (Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-M_PI / 2 - 0.34, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  T_vehicle_camera.translation() = Eigen::Vector3d(0.159, 0.12, 1.528);
  const Eigen::Matrix4d T_target_source = KnownPose();
  const Eigen::Vector4d p(0.7, -0.2, 6.0, 1.0);
  const Eigen::Vector4d expected =
      T_vehicle_camera.inverse().matrix() * T_target_source * T_vehicle_camera.matrix() * p;
  const torch::Tensor T =
      CameraMotion(torch::stack({ToTensor(Eigen::Matrix4d::Identity()), ToTensor(T_target_source)}),
                   ToTensor(T_vehicle_camera.matrix()));
  ASSERT_EQ(T.sizes(), (std::vector<int64_t>{2, 4, 4}));
  EXPECT_TRUE(torch::allclose(T[0], torch::eye(4, torch::kFloat64), 0.0, 1e-12));
  const torch::Tensor mapped =
      torch::matmul(T[1], torch::tensor({0.7, -0.2, 6.0, 1.0}, torch::kFloat64));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mapped[i].item<double>(), expected(i), 1e-9);
}

TEST(CorrespondenceLoss, IsSmallAtTheTrueMatchesAndLargeElsewhere) {
  // Source descriptors copied from the target at known pixels: the matcher's distribution peaks
  // there, so the loss at those pixels is near 0 and at pixels 5 away it is large.
  torch::manual_seed(3);
  const int width = 32, height = 24;
  const torch::Tensor target = NormaliseDescriptors(torch::randn({1, 64, height, width}));
  const torch::Tensor truth = torch::tensor({{{5.0f, 4.0f}, {20.0f, 10.0f}, {12.0f, 17.0f}}});
  const SoftMatches matches = SoftMatch(SampleAt(target, truth, width, height), target, 0.01);
  const torch::Tensor all = torch::ones({1, 3});
  EXPECT_LT(CorrespondenceLoss(matches.logits, truth + 0.3, all, width).item<float>(), 1e-3);
  const torch::Tensor wrong = truth + torch::tensor({5.0f, 5.0f});
  EXPECT_GT(CorrespondenceLoss(matches.logits, wrong, all, width).item<float>(), 20.0);

  // Only masked keypoints count; none masked gives 0.
  const torch::Tensor mixed = torch::cat({truth.narrow(1, 0, 2), wrong.narrow(1, 2, 1)}, 1);
  const torch::Tensor first_two = torch::tensor({{1.0f, 1.0f, 0.0f}});
  EXPECT_LT(CorrespondenceLoss(matches.logits, mixed, first_two, width).item<float>(), 1e-3);
  EXPECT_EQ(CorrespondenceLoss(matches.logits, wrong, torch::zeros({1, 3}), width).item<float>(),
            0.0f);
}

/// One pair of a random 64x64 image with itself: points on a plane 5 m ahead, x = (u - 32) / 50
/// and y = (v - 32) / 50, all valid, the identity as the true pose and the camera mount.
PairBatch SelfPair() {
  PairBatch batch;
  batch.source_images = torch::rand({1, 3, 64, 64});
  batch.target_images = batch.source_images.clone();
  const torch::Tensor u =
      torch::arange(64, torch::kFloat32).view({1, 1, 1, 64}).expand({1, 1, 64, 64});
  const torch::Tensor v =
      torch::arange(64, torch::kFloat32).view({1, 1, 64, 1}).expand({1, 1, 64, 64});
  batch.source_points =
      torch::cat({(u - 32) / 50, (v - 32) / 50, torch::full({1, 1, 64, 64}, 5.0f)}, 1);
  batch.target_points = batch.source_points.clone();
  batch.source_valid = torch::ones({1, 1, 64, 64});
  batch.target_valid = batch.source_valid.clone();
  batch.T_vehicle_camera = torch::eye(4);
  batch.T_target_source = torch::eye(4).unsqueeze(0);
  return batch;
}

TEST(CorrectKeypointMatches, CountsMatchesThatAgreeWithTheGroundTruth) {
  // The same image as source and target: every keypoint matches itself. With the true relative
  // pose (identity) all 16 matches are correct; with a pose 1 m off, none is.
  torch::manual_seed(5);
  UNet network(4, 1);
  network->eval();
  torch::NoGradGuard no_grad;
  PairBatch batch = SelfPair();
  const NetworkOutput output =
      network->forward(torch::cat({batch.source_images, batch.target_images}, 0));
  EXPECT_EQ(CorrectKeypointMatches(output, batch, 0.15)[0].item<int64_t>(), 16);
  batch.T_target_source[0][0][3] = 1.0f;
  EXPECT_EQ(CorrectKeypointMatches(output, batch, 0.15)[0].item<int64_t>(), 0);
  // Invalid target depth: no match counts.
  batch.T_target_source[0][0][3] = 0.0f;
  batch.target_valid.zero_();
  EXPECT_EQ(CorrectKeypointMatches(output, batch, 0.15)[0].item<int64_t>(), 0);
}

TEST(VerifyMatches, CountsRansacInliersWithinTheirPixelTolerance) {
  // As above, with a pinhole that projects the points onto their pixels (f 250 at 5 m: x =
  // (u - 32) / 50); each keypoint's dense match lands within 0.6 px of it. All 16 matches survive
  // RANSAC. A ground truth 1 cm off moves the true pixels
  // by 0.5 px, within 2 px; 10 cm moves them 5 px, and none counts (RANSAC still succeeds: it
  // sees only the matches).
  torch::manual_seed(5);
  UNet network(4, 1);
  // Batch statistics: a fresh network's running ones leave its channels unnormalised, and the
  // largest would swamp every ZNCC.
  network->train();
  torch::NoGradGuard no_grad;
  PairBatch batch = SelfPair();
  batch.intrinsics = {.fu = 250, .fv = 250, .cu = 32, .cv = 32, .baseline_m = 0.24};
  batch.crop_origin = torch::zeros({1, 2});
  const NetworkOutput output =
      network->forward(torch::cat({batch.source_images, batch.target_images}, 0));
  VerifiedMatches verified = VerifyMatches(output, batch, 0.01, 2.0);
  ASSERT_EQ(verified.counts.size(), 1u);
  EXPECT_EQ(verified.counts[0], 16);
  EXPECT_TRUE(verified.estimated[0]);
  EXPECT_LT(verified.T_estimate[0].translation().norm(), 5e-3);  // 0.6 px is 1.2 cm at 5 m
  batch.T_target_source[0][0][3] = 0.01f;
  EXPECT_EQ(VerifyMatches(output, batch, 0.01, 2.0).counts[0], 16);
  batch.T_target_source[0][0][3] = 0.1f;
  verified = VerifyMatches(output, batch, 0.01, 2.0);
  EXPECT_EQ(verified.counts[0], 0);
  EXPECT_TRUE(verified.estimated[0]);
}

TEST(SoftMatch, FindsAKnownShiftToSubPixel) {
  // A smooth random descriptor map (noise blurred over a few pixels, as encoder features are);
  // the source descriptors are read 3.4 columns left of and 2.7 rows above where the target has
  // them, between pixels, so each match should land 3.4 right and 2.7 down of its source point.
  torch::manual_seed(7);
  torch::Tensor field = torch::randn({1, 64, 40, 48});
  for (int pass = 0; pass < 3; ++pass) {
    field = torch::avg_pool2d(field, 5, /*stride=*/1, /*padding=*/2, /*ceil_mode=*/false,
                              /*count_include_pad=*/false);
  }
  const torch::Tensor target = NormaliseDescriptors(field);
  const torch::Tensor source_points =
      torch::tensor({{{12.0f, 10.0f}, {28.0f, 16.0f}, {20.0f, 24.0f}}});
  const torch::Tensor shifted = source_points + torch::tensor({3.4f, 2.7f});
  const torch::Tensor source = SampleAt(target, shifted, 48, 40);
  const SoftMatches matches = SoftMatch(source, target, 0.01);
  for (int i = 0; i < 3; ++i) {
    const double du = matches.points[0][i][0].item<float>() - shifted[0][i][0].item<float>();
    const double dv = matches.points[0][i][1].item<float>() - shifted[0][i][1].item<float>();
    // Between the pixels: closer than the nearest pixel's 0.4 and 0.3 (the soft arg-max at this
    // temperature leans towards that pixel by up to ~0.2).
    EXPECT_LT(std::abs(du), 0.25) << i;
    EXPECT_LT(std::abs(dv), 0.25) << i;
    EXPECT_GT(matches.zncc[0][i].item<float>(), 0.95);
  }
}

TEST(PointsFromDisparity, InverseStereoModelAndValidity) {
  const StereoIntrinsics intrinsics{.fu = 400, .fv = 400, .cu = 1.5, .cv = 0.5, .baseline_m = 0.2};
  torch::Tensor disparity = torch::full({1, 1, 2, 4}, 8.0);
  disparity[0][0][1][3] = 0.0;   // invalid
  disparity[0][0][0][0] = 1e-4;  // beyond 400 m
  const auto [points, valid] = PointsFromDisparity(disparity, intrinsics);
  // Pixel (u 2, v 1): z = 0.2 * 400 / 8 = 10, x = 0.2 / 8 * 0.5, y = 0.2 / 8 * 0.5.
  EXPECT_NEAR(points[0][2][1][2].item<float>(), 10.0, 1e-5);
  EXPECT_NEAR(points[0][0][1][2].item<float>(), 0.0125, 1e-6);
  EXPECT_NEAR(points[0][1][1][2].item<float>(), 0.0125, 1e-6);
  EXPECT_EQ(valid[0][0][1][2].item<float>(), 1.0f);
  EXPECT_EQ(valid[0][0][1][3].item<float>(), 0.0f);
  EXPECT_EQ(valid[0][0][0][0].item<float>(), 0.0f);
}

TEST(WeightedSvdPose, RecoversAKnownPoseAndIgnoresZeroWeights) {
  torch::manual_seed(1);
  const torch::Tensor source = torch::randn({1, 20, 3}, torch::kFloat64) * 5.0;
  const torch::Tensor T = ToTensor(KnownPose());
  torch::Tensor target =
      torch::matmul(source, T.narrow(0, 0, 3).narrow(1, 0, 3).t()) + T.narrow(0, 0, 3).select(1, 3);
  torch::Tensor weights = torch::rand({1, 20}, torch::kFloat64) + 0.1;
  // Two gross outliers with zero weight.
  target[0][3] += 10.0;
  target[0][11] -= 7.0;
  weights[0][3] = 0.0;
  weights[0][11] = 0.0;
  const torch::Tensor estimate = WeightedSvdPose(source, target, weights);
  EXPECT_LT((estimate[0] - T).abs().max().item<double>(), 1e-9);
}

TEST(WeightedSvdPose, GradientsMatchNumericJacobians) {
  // f(source, target, weights) = sum(C .* T_estimate) for a fixed random C; analytic gradients
  // by autograd against central differences, in double precision.
  torch::manual_seed(2);
  const torch::Tensor C = torch::randn({1, 4, 4}, torch::kFloat64);
  const torch::Tensor source0 = torch::randn({1, 8, 3}, torch::kFloat64) * 3.0;
  const torch::Tensor T = ToTensor(KnownPose());
  const torch::Tensor target0 = torch::matmul(source0, T.narrow(0, 0, 3).narrow(1, 0, 3).t()) +
                                T.narrow(0, 0, 3).select(1, 3) +
                                0.05 * torch::randn({1, 8, 3}, torch::kFloat64);
  const torch::Tensor weights0 = torch::rand({1, 8}, torch::kFloat64) + 0.2;
  auto f = [&](const torch::Tensor& s, const torch::Tensor& t, const torch::Tensor& w) {
    return (C * WeightedSvdPose(s, t, w)).sum();
  };
  std::vector<torch::Tensor> inputs = {source0.clone().requires_grad_(true),
                                       target0.clone().requires_grad_(true),
                                       weights0.clone().requires_grad_(true)};
  const std::vector<torch::Tensor> analytic =
      torch::autograd::grad({f(inputs[0], inputs[1], inputs[2])}, inputs);
  const double h = 1e-6;
  for (int which = 0; which < 3; ++which) {
    const torch::Tensor flat = inputs[which].detach().reshape(-1);
    for (int64_t k = 0; k < flat.numel(); ++k) {
      std::vector<torch::Tensor> plus = {source0.clone(), target0.clone(), weights0.clone()};
      std::vector<torch::Tensor> minus = {source0.clone(), target0.clone(), weights0.clone()};
      plus[which].view(-1)[k] += h;
      minus[which].view(-1)[k] -= h;
      const double numeric =
          (f(plus[0], plus[1], plus[2]) - f(minus[0], minus[1], minus[2])).item<double>() / (2 * h);
      EXPECT_NEAR(analytic[which].reshape(-1)[k].item<double>(), numeric, 1e-5)
          << "input " << which << " element " << k;
    }
  }
}

/// Checks the autograd gradients of the scalar `f(inputs)` against central differences of step
/// `h`, element by element of each input (double precision), within `tolerance`.
void ExpectGradientsMatchNumeric(
    const std::function<torch::Tensor(const std::vector<torch::Tensor>&)>& f,
    const std::vector<torch::Tensor>& values, double h, double tolerance) {
  std::vector<torch::Tensor> inputs;
  for (const torch::Tensor& v : values) inputs.push_back(v.clone().requires_grad_(true));
  const std::vector<torch::Tensor> analytic = torch::autograd::grad({f(inputs)}, inputs);
  for (std::size_t which = 0; which < values.size(); ++which) {
    for (int64_t k = 0; k < values[which].numel(); ++k) {
      std::vector<torch::Tensor> plus, minus;
      for (const torch::Tensor& v : values) {
        plus.push_back(v.clone());
        minus.push_back(v.clone());
      }
      plus[which].view(-1)[k] += h;
      minus[which].view(-1)[k] -= h;
      const double numeric = (f(plus) - f(minus)).item<double>() / (2 * h);
      EXPECT_NEAR(analytic[which].reshape(-1)[k].item<double>(), numeric, tolerance)
          << "input " << which << " element " << k;
    }
  }
}

TEST(SampleAt, GradientsMatchNumericJacobians) {
  // A coarse map (half the image) sampled at points off the pixel grid, where bilinear sampling
  // is smooth: gradients by the map's values and by the points.
  torch::manual_seed(4);
  const torch::Tensor map = torch::randn({1, 3, 6, 8}, torch::kFloat64);
  const torch::Tensor points =
      torch::tensor({{{3.3, 2.6}, {9.7, 5.2}, {12.4, 8.9}}}, torch::kFloat64);
  const torch::Tensor C = torch::randn({1, 3, 3}, torch::kFloat64);
  ExpectGradientsMatchNumeric(
      [&](const std::vector<torch::Tensor>& in) {
        return (C * SampleAt(in[0], in[1], 16, 12)).sum();
      },
      {map, points}, 1e-6, 1e-6);
}

TEST(DescriptorsAt, GradientsMatchNumericJacobians) {
  // Two encoder levels, sampled, concatenated and normalised.
  torch::manual_seed(5);
  const torch::Tensor fine = torch::randn({1, 2, 12, 16}, torch::kFloat64);
  const torch::Tensor coarse = torch::randn({1, 3, 6, 8}, torch::kFloat64);
  const torch::Tensor points = torch::tensor({{{3.3, 2.6}, {9.7, 5.2}}}, torch::kFloat64);
  const torch::Tensor C = torch::randn({1, 5, 2}, torch::kFloat64);
  ExpectGradientsMatchNumeric(
      [&](const std::vector<torch::Tensor>& in) {
        return (C * DescriptorsAt({in[0], in[1]}, in[2], 16, 12)).sum();
      },
      {fine, coarse, points}, 1e-6, 1e-6);
}

TEST(SoftMatch, GradientsMatchNumericJacobians) {
  // At a temperature of 0.5 (the function is the same at 0.01, where central differences are
  // ill-conditioned): gradients of the matched points and ZNCCs by both descriptor sets.
  torch::manual_seed(6);
  const torch::Tensor source = torch::randn({1, 4, 3}, torch::kFloat64);
  const torch::Tensor target = torch::randn({1, 4, 3, 5}, torch::kFloat64);
  const torch::Tensor C = torch::randn({1, 3, 2}, torch::kFloat64);
  const torch::Tensor D = torch::randn({1, 3}, torch::kFloat64);
  ExpectGradientsMatchNumeric(
      [&](const std::vector<torch::Tensor>& in) {
        const SoftMatches m = SoftMatch(NormaliseDescriptors(in[0]), in[1], 0.5);
        return (C * m.points).sum() + (D * m.zncc).sum();
      },
      {source, target}, 1e-6, 1e-6);
}

TEST(CorrespondenceLoss, GradientsMatchNumericJacobians) {
  torch::manual_seed(7);
  const int width = 5, height = 3;
  const torch::Tensor logits = torch::randn({1, 2, width * height}, torch::kFloat64);
  const torch::Tensor pixels = torch::tensor({{{1.2, 0.7}, {3.8, 2.1}}}, torch::kFloat64);
  const torch::Tensor mask = torch::tensor({{1.0, 1.0}}, torch::kFloat64);
  ExpectGradientsMatchNumeric(
      [&](const std::vector<torch::Tensor>& in) {
        return CorrespondenceLoss(in[0], pixels, mask, width);
      },
      {logits}, 1e-6, 1e-7);
}

TEST(Se3Log, MatchesTheClosedFormAndIsZeroAtIdentity) {
  // A pure rotation about z by 0.7 rad with translation along x: phi = (0, 0, 0.7), and
  // rho = J^-1 t, checked through exp: t = J rho with J of a rotation about z.
  const double angle = 0.7;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.2, 0.0, 0.3);
  const torch::Tensor xi = Se3Log(ToTensor(T.matrix()).unsqueeze(0))[0];
  EXPECT_NEAR(xi[5].item<double>(), angle, 1e-9);
  EXPECT_NEAR(xi[3].item<double>(), 0.0, 1e-9);
  // J for a rotation about z: [[s/a, -(1-c)/a, 0], [(1-c)/a, s/a, 0], [0, 0, 1]].
  Eigen::Matrix3d J;
  const double s = std::sin(angle), c = std::cos(angle);
  J << s / angle, -(1 - c) / angle, 0, (1 - c) / angle, s / angle, 0, 0, 0, 1;
  const Eigen::Vector3d rho(xi[0].item<double>(), xi[1].item<double>(), xi[2].item<double>());
  EXPECT_LT((J * rho - T.translation()).norm(), 1e-9);

  const torch::Tensor zero = Se3Log(torch::eye(4, torch::kFloat64).unsqueeze(0));
  EXPECT_LT(zero.abs().max().item<double>(), 1e-12);
}

TEST(Se3Log, GradientsAreFiniteAndMatchNumericNearIdentity) {
  // Near the identity (the series branch) and away from it (the closed form).
  for (const double angle : {1e-5, 0.4}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(angle, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.3, -0.2, 0.1);
    const torch::Tensor T0 = ToTensor(T.matrix()).unsqueeze(0);
    const torch::Tensor weights = torch::tensor({1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, torch::kFloat64);
    auto f = [&](const torch::Tensor& x) { return (Se3Log(x)[0] * weights).sum(); };
    torch::Tensor input = T0.clone().requires_grad_(true);
    const torch::Tensor analytic = torch::autograd::grad({f(input)}, {input})[0];
    EXPECT_TRUE(torch::isfinite(analytic).all().item<bool>());
    const double h = 1e-7;
    for (int k = 0; k < 12; ++k) {
      torch::Tensor plus = T0.clone(), minus = T0.clone();
      plus.view(-1)[k] += h;
      minus.view(-1)[k] -= h;
      const double numeric = (f(plus) - f(minus)).item<double>() / (2 * h);
      EXPECT_NEAR(analytic.view(-1)[k].item<double>(), numeric, 1e-4)
          << "angle " << angle << " element " << k;
    }
  }
}

TEST(Se3Log, Float32InputGivesTheDoublePrecisionValuesAndGradientsAtSmallAngles) {
  // Angles where the closed-form coefficient cancels in float32.
  for (const double angle : {3e-3, 0.02, 0.08}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(angle, Eigen::Vector3d(0.1, -0.2, 1.0).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.5, -0.3, 0.05);
    const torch::Tensor T64 = ToTensor(T.matrix()).unsqueeze(0);
    const torch::Tensor weights = torch::tensor({1.0, 50.0, 1.0, 1.0, 1.0, 10.0}, torch::kFloat64);
    torch::Tensor in32 = T64.to(torch::kFloat32).requires_grad_(true);
    torch::Tensor in64 = T64.clone().requires_grad_(true);
    const torch::Tensor xi32 = Se3Log(in32);
    const torch::Tensor xi64 = Se3Log(in64);
    EXPECT_EQ(xi32.scalar_type(), torch::kFloat32);
    EXPECT_LT((xi32.to(torch::kFloat64) - xi64).abs().max().item<double>(), 1e-6) << angle;
    const torch::Tensor g32 =
        torch::autograd::grad({(xi32[0].to(torch::kFloat64) * weights).sum()}, {in32})[0];
    const torch::Tensor g64 = torch::autograd::grad({(xi64[0] * weights).sum()}, {in64})[0];
    EXPECT_LT((g32.to(torch::kFloat64) - g64).abs().max().item<double>(), 1e-3) << angle;
  }
}

}  // namespace
}  // namespace vtrb::localization::learned
