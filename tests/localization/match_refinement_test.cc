#include "localization/matching/match_refinement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "localization/navigator/localizer.h"
#include "localization/vo/visual_odometry.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

constexpr int kChannels = 32;

/// A normalised descriptor (zero mean, unit deviation, divided by sqrt(C)), as learned ones are.
std::vector<float> Normalised(std::vector<float> d) {
  double mean = 0.0, square = 0.0;
  for (const float v : d) mean += v;
  mean /= d.size();
  for (const float v : d) square += (v - mean) * (v - mean);
  const double scale = 1.0 / std::sqrt(square + 1e-12);
  for (float& v : d) v = static_cast<float>((v - mean) * scale);
  return d;
}

/// Descriptors of an image with a few distinct spots: at pixel p, the sum of each spot's own
/// descriptor weighted by a Gaussian of the distance to it, normalised. The ZNCC with a spot's
/// descriptor peaks at the spot; away from all spots the field is flat noise.
class SpotField : public DescriptorField {
 public:
  SpotField(std::vector<Eigen::Vector2f> spots, std::vector<std::vector<float>> descriptors,
            double sigma_px)
      : spots_(std::move(spots)), descriptors_(std::move(descriptors)), sigma_px_(sigma_px) {}

  cv::Mat At(const std::vector<Eigen::Vector2f>& pixels, int) const override {
    cv::Mat rows(static_cast<int>(pixels.size()), kChannels, CV_32F);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      EXPECT_TRUE(pixels[i].x() >= -30 && pixels[i].x() <= 540);  // near the image only
      // A fixed background pattern keeps the normalisation defined far from every spot.
      std::vector<float> d(kChannels);
      for (int c = 0; c < kChannels; ++c) d[c] = 1e-3f * std::sin(0.7f * c + 0.01f * pixels[i].x());
      for (std::size_t s = 0; s < spots_.size(); ++s) {
        const double w =
            std::exp(-(pixels[i] - spots_[s]).squaredNorm() / (2.0 * sigma_px_ * sigma_px_));
        for (int c = 0; c < kChannels; ++c) d[c] += static_cast<float>(w) * descriptors_[s][c];
      }
      const std::vector<float> n = Normalised(d);
      std::copy(n.begin(), n.end(), rows.ptr<float>(static_cast<int>(i)));
    }
    return rows;
  }
  cv::Size image_size() const override { return {512, 384}; }
  std::vector<int> channel_groups() const override { return {kChannels}; }

 private:
  std::vector<Eigen::Vector2f> spots_;
  std::vector<std::vector<float>> descriptors_;
  double sigma_px_;
};

std::vector<std::vector<float>> RandomDescriptors(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> value(0.0f, 1.0f);
  std::vector<std::vector<float>> out(count, std::vector<float>(kChannels));
  for (auto& d : out) {
    for (float& v : d) v = value(rng);
    d = Normalised(d);
  }
  return out;
}

cv::Mat Rows(const std::vector<std::vector<float>>& descriptors, const std::vector<int>& which) {
  cv::Mat rows(static_cast<int>(which.size()), kChannels, CV_32F);
  for (std::size_t i = 0; i < which.size(); ++i) {
    std::copy(descriptors[which[i]].begin(), descriptors[which[i]].end(),
              rows.ptr<float>(static_cast<int>(i)));
  }
  return rows;
}

TEST(MatchRefinement, MovesMatchesToTheSpotWithinTheRadiusAndReadsItsLandmark) {
  // Three spots; the live keypoints sit off them by up to 9 px (a keypoint grid's error).
  const std::vector<Eigen::Vector2f> spots = {{100.3f, 200.6f}, {300.0f, 100.0f}, {5.0f, 190.0f}};
  const std::vector<std::vector<float>> descriptors = RandomDescriptors(3, 1);
  StereoFeatures live;
  live.features.keypoints = {{107.5f, 207.5f}, {291.5f, 95.5f}, {-3.0f + 8.0f, 183.0f}};
  live.features.field = std::make_shared<SpotField>(spots, descriptors, 2.0);
  // Stereo depth everywhere except left of u = 50: the landmark encodes the pixel.
  live.landmark_at = [](const Eigen::Vector2f& p) -> std::optional<Eigen::Vector3d> {
    if (p.x() < 50.f) return std::nullopt;
    return Eigen::Vector3d(p.x(), p.y(), 1.0);
  };

  // Matches: keypoint 0 with spot 0, keypoint 1 with spot 1, keypoint 2 with spot 2 (no depth
  // there), and keypoint 1 once more with spot 0, 200 px away (out of reach).
  const std::vector<int> live_index = {0, 1, 2, 1};
  const std::vector<std::optional<RefinedMatch>> refined = RefineMatches(
      live, live_index, Rows(descriptors, {0, 1, 2, 0}), {.radius_px = 12.0, .step_px = 1.0});
  ASSERT_EQ(refined.size(), 4u);
  ASSERT_TRUE(refined[0] && refined[1]);
  EXPECT_NEAR(refined[0]->pixel.x(), 100.3f, 0.5f);
  EXPECT_NEAR(refined[0]->pixel.y(), 200.6f, 0.5f);
  EXPECT_NEAR(refined[1]->pixel.x(), 300.0f, 0.5f);
  EXPECT_NEAR(refined[1]->pixel.y(), 100.0f, 0.5f);
  EXPECT_NEAR(refined[0]->landmark_vehicle.x(), refined[0]->pixel.x(), 1e-6);
  EXPECT_NEAR(refined[1]->landmark_vehicle.y(), refined[1]->pixel.y(), 1e-6);
  EXPECT_FALSE(refined[2]);  // spot 2 found at u = 5, where stereo has no depth
  // Spot 1's descriptor matched with keypoint 1 and spot 0's with the same keypoint give
  // different pixels: the refinement is per match, not per keypoint.
  ASSERT_TRUE(refined[3]);
  EXPECT_GT((refined[3]->pixel - refined[1]->pixel).norm(), 1.0f);

  // A coarser grid still lands within a pixel; candidates off the image are skipped (spot 2's
  // keypoint at u = 5 has 12 px of candidates to its left).
  const auto coarse = RefineMatches(live, {0}, Rows(descriptors, {0}), {.step_px = 2.0});
  ASSERT_TRUE(coarse[0]);
  EXPECT_LT((coarse[0]->pixel - spots[0]).norm(), 1.0f);
}

/// Two channel groups: the first follows the image's spots (a SpotField), the second, four times
/// as strong, peaks at a fixed pixel (what deep encoder levels that see most of the image do at
/// the same pixel of nearby frames).
class TwoLevelField : public DescriptorField {
 public:
  TwoLevelField(SpotField fine, Eigen::Vector2f fixed, std::vector<float> fixed_descriptor)
      : fine_(std::move(fine)), fixed_(fixed), fixed_descriptor_(std::move(fixed_descriptor)) {}

  cv::Mat At(const std::vector<Eigen::Vector2f>& pixels, int groups) const override {
    const cv::Mat fine = fine_.At(pixels, 0);
    if (groups == 1) return fine;
    cv::Mat rows(fine.rows, 2 * kChannels, CV_32F);
    fine.copyTo(rows.colRange(0, kChannels));
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const float w = 4.0f * std::exp(-(pixels[i] - fixed_).squaredNorm() / 8.0f);
      for (int c = 0; c < kChannels; ++c) {
        rows.at<float>(static_cast<int>(i), kChannels + c) = w * fixed_descriptor_[c];
      }
    }
    return rows;
  }
  cv::Size image_size() const override { return {512, 384}; }
  std::vector<int> channel_groups() const override { return {kChannels, kChannels}; }

 private:
  SpotField fine_;
  Eigen::Vector2f fixed_;
  std::vector<float> fixed_descriptor_;
};

TEST(MatchRefinement, ComparesTheFinestLevelsOnly) {
  // The spot 8 px from the keypoint; the coarse level peaks at the keypoint's own pixel, and the
  // taught descriptor has that strong coarse part too (the same pixel of a nearby frame).
  const std::vector<std::vector<float>> descriptors = RandomDescriptors(2, 3);
  const Eigen::Vector2f keypoint(200.0f, 150.0f), spot(206.0f, 155.0f);
  StereoFeatures live;
  live.features.keypoints = {keypoint};
  live.features.field = std::make_shared<TwoLevelField>(SpotField({spot}, {descriptors[0]}, 2.0),
                                                        keypoint, descriptors[1]);
  live.landmark_at = [](const Eigen::Vector2f& p) -> std::optional<Eigen::Vector3d> {
    return Eigen::Vector3d(p.x(), p.y(), 1.0);
  };
  cv::Mat taught(1, 2 * kChannels, CV_32F);
  std::copy(descriptors[0].begin(), descriptors[0].end(), taught.ptr<float>());
  for (int c = 0; c < kChannels; ++c) taught.at<float>(0, kChannels + c) = 4.0f * descriptors[1][c];

  const auto fine = RefineMatches(live, {0}, taught, {.step_px = 1.0, .levels = 1});
  ASSERT_TRUE(fine[0]);
  EXPECT_LT((fine[0]->pixel - spot).norm(), 0.5f);
  // All levels: the coarse level's peak at the keypoint wins.
  const auto all = RefineMatches(live, {0}, taught, {.step_px = 1.0, .levels = 0});
  ASSERT_TRUE(all[0]);
  EXPECT_LT((all[0]->pixel - keypoint).norm(), 2.0f);
}

TEST(MatchRefinement, DropsMatchesWhoseSoftmaxSpreadsWide) {
  // Spots 6 px apart with the same descriptor: the softmax splits between them.
  const std::vector<std::vector<float>> descriptors = RandomDescriptors(1, 4);
  StereoFeatures live;
  live.features.keypoints = {{100.0f, 100.0f}};
  live.features.field = std::make_shared<SpotField>(
      std::vector<Eigen::Vector2f>{{97.0f, 100.0f}, {103.0f, 100.0f}},
      std::vector<std::vector<float>>{descriptors[0], descriptors[0]}, 1.0);
  live.landmark_at = [](const Eigen::Vector2f& p) -> std::optional<Eigen::Vector3d> {
    return Eigen::Vector3d(p.x(), p.y(), 1.0);
  };
  const cv::Mat taught = Rows(descriptors, {0});
  const auto kept = RefineMatches(live, {0}, taught, {.step_px = 1.0});
  ASSERT_TRUE(kept[0]);
  EXPECT_NEAR(kept[0]->pixel.x(), 100.0f, 0.5f);  // between the two
  EXPECT_FALSE(RefineMatches(live, {0}, taught, {.step_px = 1.0, .max_spread_px = 2.0})[0]);
  EXPECT_TRUE(RefineMatches(live, {0}, taught, {.step_px = 1.0, .max_spread_px = 4.0})[0]);
}

TEST(MatchRefinement, RejectsBadSettings) {
  EXPECT_THROW(CheckMatchRefinementConfig({.radius_px = -1.0}), InputError);
  EXPECT_THROW(CheckMatchRefinementConfig({.step_px = 0.0}), InputError);
  EXPECT_THROW(CheckMatchRefinementConfig({.temperature = 0.0}), InputError);
  EXPECT_THROW(CheckMatchRefinementConfig({.levels = -1}), InputError);
  EXPECT_THROW(CheckMatchRefinementConfig({.max_spread_px = -1.0}), InputError);
  EXPECT_NO_THROW(CheckMatchRefinementConfig({.radius_px = 0.0}));
}

/// A taught path of 7 vertices 0.5 m apart along +x seeing `points` (world frame, metres), with
/// keypoints at their projections and `descriptors`.
StereoFeatures SeenFrom(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<std::vector<float>>& descriptors,
                        const Pose3& T_world_vehicle, const robot::StereoRig& rig) {
  StereoFeatures seen;
  seen.features.kind = "learned";
  std::vector<int> kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = T_world_vehicle.inverse() * points[i];
    const auto pixel = rig.ProjectVehicle(p);
    if (!pixel || pixel->u < 0 || pixel->u > 511 || pixel->v < 0 || pixel->v > 383) continue;
    seen.features.keypoints.emplace_back(pixel->u, pixel->v);
    seen.features.scores.push_back(1.0f);
    seen.landmarks_vehicle.push_back(p);
    kept.push_back(static_cast<int>(i));
  }
  seen.features.descriptors = Rows(descriptors, kept);
  return seen;
}

TEST(MatchRefinement, TurnsSamePixelLandmarksIntoTheTruePoseInTheLocalizer) {
  // Points on the ground 4-14 m ahead, far enough apart in the image for their spots not to mix.
  const robot::StereoRig rig({});
  std::vector<Eigen::Vector3d> points;
  for (int row = 0; row < 5; ++row) {
    for (int col = 0; col < 8; ++col) {
      points.emplace_back(4.0 + 2.5 * row, -3.5 + 1.0 * col + 0.3 * row, 0.0);
    }
  }
  const std::vector<std::vector<float>> descriptors =
      RandomDescriptors(static_cast<int>(points.size()), 2);
  PoseGraph map;
  for (int i = 0; i < 7; ++i) {
    map.AddKeyframe(PoseGraph::kTeachRun, i,
                    SeenFrom(points, descriptors, PlanarPose(0.5 * i, 0, 0), rig),
                    i == 0 ? Pose3::Identity() : PlanarPose(0.5, 0.0, 0.0));
  }

  // Live, 0.25 m past vertex 2 and 0.1 m left. Its keypoints and landmarks are vertex 2's own
  // (same pixel, same landmark: what a keypoint grid on a flat road gives); its descriptor field
  // has the true spots, and stereo gives the true landmark within 1.5 px of a spot.
  const Pose3 T_map_live = PlanarPose(1.25, 0.1, 0.0);
  const StereoFeatures truth = SeenFrom(points, descriptors, T_map_live, rig);
  StereoFeatures live = map.vertex({PoseGraph::kTeachRun, 2}).features;
  std::vector<std::vector<float>> truth_descriptors;
  for (int i = 0; i < truth.features.descriptors.rows; ++i) {
    const float* row = truth.features.descriptors.ptr<float>(i);
    truth_descriptors.emplace_back(row, row + kChannels);
  }
  live.features.field =
      std::make_shared<SpotField>(truth.features.keypoints, truth_descriptors, 2.0);
  live.landmark_at = [&truth](const Eigen::Vector2f& p) -> std::optional<Eigen::Vector3d> {
    for (std::size_t i = 0; i < truth.features.keypoints.size(); ++i) {
      if ((truth.features.keypoints[i] - p).norm() < 1.5f) return truth.landmarks_vehicle[i];
    }
    return std::nullopt;
  };

  auto localize = [&](double radius_px) {
    Localizer::Config config;
    config.matcher = MatcherConfigFor("learned");
    config.refinement.radius_px = radius_px;
    const Localizer localizer(map, rig, config);
    const LocalizationResult result =
        localizer.Localize(live, PlanarPose(1.0, 0.0, 0.0), std::nullopt, false);
    EXPECT_TRUE(result.success);
    return localizer.T_map_vertices()[result.vertex.index] * result.T_vertex_live;
  };
  // Without refinement: "no motion from vertex 2", 0.27 m off.
  EXPECT_NEAR((localize(0.0).translation() - T_map_live.translation()).head<2>().norm(), 0.27,
              0.01);
  // Refined: the true pose.
  EXPECT_LT((localize(20.0).translation() - T_map_live.translation()).head<2>().norm(), 0.03);
}

}  // namespace
}  // namespace vtrb::localization
