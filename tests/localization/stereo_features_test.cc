#include "localization/stereo/stereo_features.h"

#include <gtest/gtest.h>

#include "localization/map/pose_graph.h"

namespace vtrb::localization {
namespace {

TEST(MakeStereoFeatures, LiftsKeypointsToVehicleFrameLandmarksAndDropsInvalidDepth) {
  const robot::StereoRig rig({});
  const StereoMatcher matcher(rig, {});

  // A disparity map of 12 px everywhere except a hole (invalid) on the right half.
  DisparityMap disparity;
  disparity.disparity = cv::Mat(rig.height(), rig.width(), CV_32F, cv::Scalar(12.0f));
  disparity.disparity.colRange(rig.width() / 2 + 40, rig.width()).setTo(-1.0f);

  Features features;
  features.kind = "sift";
  features.keypoints = {{100.25f, 50.5f}, {400.0f, 200.0f}, {rig.cu(), rig.cv()}};
  features.scores = {1.0f, 2.0f, 3.0f};
  features.descriptors = (cv::Mat_<float>(3, 2) << 1, 2, 3, 4, 5, 6);
  const StereoFeatures stereo = MakeStereoFeatures(features, disparity, matcher, rig);

  // The keypoint in the hole is dropped together with its score and descriptor.
  ASSERT_EQ(stereo.features.size(), 2u);
  EXPECT_EQ(stereo.features.kind, "sift");
  EXPECT_EQ(stereo.features.scores, (std::vector<float>{1.0f, 3.0f}));
  EXPECT_EQ(stereo.features.descriptors.rows, 2);
  EXPECT_EQ(stereo.features.descriptors.at<float>(1, 0), 5.0f);

  // Landmarks in the vehicle frame: the principal point's is on the optical axis at f b / d.
  const double depth = rig.fu() * rig.baseline() / 12.0;
  const Eigen::Vector3d expected = rig.T_vehicle_left() * Eigen::Vector3d(0, 0, depth);
  EXPECT_LT((stereo.landmarks_vehicle[1] - expected).norm(), 1e-9);
  // Each landmark projects back to its keypoint.
  for (std::size_t i = 0; i < stereo.features.size(); ++i) {
    const auto pixel = rig.ProjectVehicle(stereo.landmarks_vehicle[i]);
    ASSERT_TRUE(pixel);
    EXPECT_NEAR(pixel->u, stereo.features.keypoints[i].x(), 1e-6);
    EXPECT_NEAR(pixel->v, stereo.features.keypoints[i].y(), 1e-6);
    EXPECT_NEAR(pixel->disparity, 12.0, 1e-6);
  }
}

/// A field whose descriptor at a pixel is (u, v).
class PixelField : public DescriptorField {
 public:
  cv::Mat At(const std::vector<Eigen::Vector2f>& pixels, int) const override {
    cv::Mat rows(static_cast<int>(pixels.size()), 2, CV_32F);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      rows.at<float>(static_cast<int>(i), 0) = pixels[i].x();
      rows.at<float>(static_cast<int>(i), 1) = pixels[i].y();
    }
    return rows;
  }
  cv::Size image_size() const override { return {512, 384}; }
  std::vector<int> channel_groups() const override { return {2}; }
};

TEST(MakeStereoFeatures, KeepsADescriptorFieldWithLandmarksAnywhereAndAMapDropsThem) {
  const robot::StereoRig rig({});
  const StereoMatcher matcher(rig, {});
  DisparityMap disparity;
  disparity.disparity = cv::Mat(rig.height(), rig.width(), CV_32F, cv::Scalar(12.0f));
  disparity.disparity.colRange(300, rig.width()).setTo(-1.0f);
  Features features;
  features.kind = "learned";
  features.keypoints = {{100.0f, 50.0f}};
  features.scores = {1.0f};
  features.descriptors = (cv::Mat_<float>(1, 2) << 100, 50);
  features.field = std::make_shared<PixelField>();

  StereoFeatures stereo = MakeStereoFeatures(features, disparity, matcher, rig);
  ASSERT_EQ(stereo.features.field, features.field);
  ASSERT_TRUE(stereo.landmark_at);
  // The landmark at the keypoint is its landmark; anywhere else, the stereo model's; none in the
  // hole. The disparity map is copied: changing it afterwards changes nothing.
  disparity.disparity.setTo(-1.0f);
  EXPECT_LT((*stereo.landmark_at({100.0f, 50.0f}) - stereo.landmarks_vehicle[0]).norm(), 1e-9);
  const auto elsewhere = stereo.landmark_at({250.0f, 300.0f});
  ASSERT_TRUE(elsewhere);
  const auto pixel = rig.ProjectVehicle(*elsewhere);
  EXPECT_NEAR(pixel->u, 250.0, 1e-6);
  EXPECT_NEAR(pixel->v, 300.0, 1e-6);
  EXPECT_FALSE(stereo.landmark_at({400.0f, 300.0f}));

  // Classical features have neither; a map keeps the features without them.
  features.field.reset();
  EXPECT_FALSE(MakeStereoFeatures(features, disparity, matcher, rig).landmark_at);
  PoseGraph map;
  map.AddKeyframe(PoseGraph::kTeachRun, 0, stereo, Pose3::Identity());
  const StereoFeatures& kept = map.vertex({PoseGraph::kTeachRun, 0}).features;
  EXPECT_FALSE(kept.features.field);
  EXPECT_FALSE(kept.landmark_at);
  EXPECT_EQ(kept.landmarks_vehicle.size(), 1u);
}

}  // namespace
}  // namespace vtrb::localization
