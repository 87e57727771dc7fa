#include "localization/stereo/stereo_matcher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "robot/util/input_error.h"
#include "tests/localization/shifted_pair.h"

namespace vtrb::localization {
namespace {

using testing::ShiftedPair;

TEST(StereoMatcher, RecoversAConstantDisparityAndItsDepth) {
  const robot::StereoRig rig({});
  const StereoMatcher matcher(rig, {});
  const int shift = 12;
  const auto [left, right] = ShiftedPair(rig.width(), rig.height(), shift);
  const DisparityMap map = matcher.Match(left, right);

  // Inside the image (away from the search band on the left), disparities are the shift.
  std::vector<float> valid;
  for (int row = 20; row < rig.height() - 20; ++row) {
    for (int col = 80; col < rig.width() - 20; ++col) {
      const float d = map.disparity.at<float>(row, col);
      if (d > 0) valid.push_back(d);
    }
  }
  ASSERT_GT(valid.size(), 100000u);
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  EXPECT_NEAR(valid[valid.size() / 2], shift, 0.25);

  // The inverse stereo model: z = f b / d.
  Eigen::Vector3d point;
  ASSERT_TRUE(matcher.PointAt(map, rig.cu(), rig.cv(), point));
  EXPECT_NEAR(point.z(), rig.fu() * rig.baseline() / shift, 0.2);
  EXPECT_NEAR(point.x(), 0.0, 1e-9);
  EXPECT_FALSE(matcher.PointAt(map, -5, 10, point));
}

TEST(StereoMatcher, TheDepthMaskIsWherePointAtGivesAPoint) {
  const robot::StereoRig rig({});
  const StereoMatcher matcher(rig, {.max_depth_m = 30.0});
  // Invalid (0 and negative), too far (z = f b / d beyond 30 m), and valid disparities.
  const double too_far = 0.5 * rig.fu() * rig.baseline() / 30.0;
  DisparityMap map{cv::Mat(rig.height(), rig.width(), CV_32F, cv::Scalar(12.0f))};
  map.disparity.rowRange(0, 10).setTo(0.0f);
  map.disparity.rowRange(10, 20).setTo(-1.0f);
  map.disparity.rowRange(20, 30).setTo(static_cast<float>(too_far));
  const cv::Mat mask = matcher.DepthMask(map);
  ASSERT_EQ(mask.type(), CV_8UC1);
  ASSERT_EQ(mask.size(), map.disparity.size());
  EXPECT_EQ(cv::countNonZero(mask.rowRange(0, 30)), 0);
  EXPECT_EQ(cv::countNonZero(mask.rowRange(30, rig.height())), (rig.height() - 30) * rig.width());
  Eigen::Vector3d point;
  for (int row = 0; row < rig.height(); row += 7) {
    for (int col = 0; col < rig.width(); col += 7) {
      EXPECT_EQ(mask.at<std::uint8_t>(row, col) > 0, matcher.PointAt(map, col, row, point));
    }
  }
}

TEST(StereoMatcher, RejectsBadSettingsNamingTheField) {
  const robot::StereoRig rig({});
  StereoMatcher::Config config;
  config.num_disparities = 40;
  try {
    StereoMatcher matcher(rig, config);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("num_disparities"), std::string::npos);
  }
  config = {};
  config.block_size = 4;
  EXPECT_THROW(StereoMatcher(rig, config), InputError);
}

}  // namespace
}  // namespace vtrb::localization
