#include "localization/stereo/stereo_features.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace vtrb::localization
