#include "scenarios/pose_error.h"

#include <gtest/gtest.h>

#include <numbers>

namespace vtrb::scenarios {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(PoseError, MeasuresTheHorizontalMoveAndTheHeadingInTheTruthsFrame) {
  // The truth turned 90 deg: an estimate 0.3 m ahead of it along its own x is 0.3 m off, whatever
  // the frame's axes, and 12 deg of extra heading either way is 12 deg.
  const Pose3 truth = PlanarPose(2.0, -1.0, 90.0 * kDeg);
  Pose3 estimate = truth * PlanarPose(0.3, 0.0, 12.0 * kDeg);
  estimate.translation().z() += 0.8;  // height is not part of it
  const PlanarError error = PlanarErrorOf(truth, estimate);
  EXPECT_NEAR(error.m, 0.3, 1e-12);
  EXPECT_NEAR(error.deg, 12.0, 1e-9);
  EXPECT_NEAR(PlanarErrorOf(truth, truth * PlanarPose(0.0, -0.4, -7.0 * kDeg)).deg, 7.0, 1e-9);
  EXPECT_NEAR(PlanarErrorOf(truth, truth).m, 0.0, 1e-12);
}

TEST(PoseError, WrongBeyondHalfAMetreOrFiveDegrees) {
  EXPECT_FALSE(IsWrongPose({0.49, 4.9}));
  EXPECT_FALSE(IsWrongPose({0.5, 5.0}));
  EXPECT_TRUE(IsWrongPose({0.51, 0.0}));
  EXPECT_TRUE(IsWrongPose({0.0, 5.1}));
  EXPECT_TRUE(IsWrongPose({2.5, 30.0}));
}

}  // namespace
}  // namespace vtrb::scenarios
