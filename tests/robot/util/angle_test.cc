#include "robot/util/angle.h"

#include <gtest/gtest.h>

#include <numbers>

namespace vtrb {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, KeepsAnglesInsideTheHalfOpenCircle) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(1.0), 1.0);
  EXPECT_DOUBLE_EQ(WrapAngle(-3.0), -3.0);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);  // pi stays: the circle is (-pi, pi]
}

TEST(WrapAngle, MapsTurnsBeyondHalfACircleTheShortWay) {
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(3.0 * kPi + 0.25), -kPi + 0.25, 1e-14);
  EXPECT_NEAR(WrapAngle(-7.0 * kPi - 0.25), kPi - 0.25, 1e-14);
  EXPECT_NEAR(WrapAngle(2.0 * kPi * 1000.0 + 0.1), 0.1, 1e-11);
}

TEST(WrapAngle, HeadingDifferencesAcrossTheSeamAreSmall) {
  // Headings just either side of +-pi are 0.2 rad apart, not 2 pi - 0.2.
  EXPECT_NEAR(WrapAngle((-kPi + 0.1) - (kPi - 0.1)), 0.2, 1e-14);
  EXPECT_NEAR(WrapAngle((kPi - 0.1) - (-kPi + 0.1)), -0.2, 1e-14);
}

}  // namespace
}  // namespace vtrb
