#include "scenarios/pose_error.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <vector>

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

/// Vertices every 0.25 m along x, and the map's poses composed from the true steps with the
/// forward step at vertex i scaled by scale(i) (the map's VO measuring the travel short or long).
struct StraightTeach {
  std::vector<Pose3> truth;
  std::vector<Pose3> map;
};
template <typename Scale>
StraightTeach Straight(int vertices, Scale scale) {
  StraightTeach teach;
  Pose3 map = PlanarPose(5.0, 3.0, 0.2);  // any frame of its own
  for (int i = 0; i < vertices; ++i) {
    teach.truth.push_back(PlanarPose(0.25 * i, 0.0, 0.0));
    if (i > 0) map = map * PlanarPose(0.25 * scale(i), 0.0, 0.0);
    teach.map.push_back(map);
  }
  return teach;
}

TEST(MapDrift, AMapThatMeasuresTheTravelShortDriftsByThatShare) {
  // 30 m, each step measured 4% short: every 10 m window is 0.4 m short.
  const StraightTeach teach = Straight(121, [](int) { return 0.96; });
  const MapDrift drift = MapDriftOf(teach.map, teach.truth, 10.0);
  EXPECT_EQ(drift.window_m, 10.0);
  EXPECT_EQ(drift.windows, 81);  // vertices 0 to 80 start a window of 40 steps
  EXPECT_NEAR(drift.max_percent, 4.0, 1e-9);
  EXPECT_NEAR(drift.max_m, 0.4, 1e-9);
  EXPECT_NEAR(drift.median_percent, 4.0, 1e-9);
}

TEST(MapDrift, FindsAShortStretchAndWhereItIs) {
  // Exact but for the step into vertex 60 (15 m), measured 0.15 m instead of 0.25 m: the windows
  // that hold it (starting from 5 m to 14.75 m) are 0.1 m (1%) off, the others not at all.
  const StraightTeach teach = Straight(161, [](int i) { return i == 60 ? 0.6 : 1.0; });
  const MapDrift drift = MapDriftOf(teach.map, teach.truth, 10.0);
  EXPECT_EQ(drift.windows, 121);
  EXPECT_NEAR(drift.max_m, 0.1, 1e-9);
  EXPECT_NEAR(drift.max_percent, 1.0, 1e-9);
  EXPECT_GE(drift.at_m, 5.0 - 1e-9);  // a window that holds it (they tie, within rounding)
  EXPECT_LT(drift.at_m, 15.0);
  EXPECT_NEAR(drift.median_percent, 0.0, 1e-9);  // 40 of 121 windows hold the step
}

TEST(MapDrift, AHeadingErrorGrowsSidewaysOverTheWindow) {
  // The map turns 2 deg at vertex 0 and is straight after: a window from vertex 0 ends
  // 10 m x sin(2 deg) sideways of the truth; later windows are exact.
  const StraightTeach truth = Straight(81, [](int) { return 1.0; });
  std::vector<Pose3> map = truth.truth;
  for (std::size_t i = 1; i < map.size(); ++i) {
    map[i] = PlanarPose(0.0, 0.0, 2.0 * kDeg) * truth.truth[i];
  }
  const MapDrift drift = MapDriftOf(map, truth.truth, 10.0);
  EXPECT_NEAR(drift.max_m, 2.0 * 10.0 * std::sin(1.0 * kDeg), 1e-9);  // chord of the turn
  EXPECT_NEAR(drift.at_m, 0.0, 1e-12);
}

TEST(MapDrift, NoWindowOnAPathShorterThanOneAndAClearErrorOnBadInput) {
  const StraightTeach teach = Straight(30, [](int) { return 0.9; });  // 7.25 m
  const MapDrift drift = MapDriftOf(teach.map, teach.truth, 10.0);
  EXPECT_EQ(drift.windows, 0);
  EXPECT_EQ(drift.max_percent, 0.0);
  EXPECT_THROW(MapDriftOf(teach.map, {teach.truth.begin(), teach.truth.end() - 1}, 10.0),
               std::invalid_argument);
  EXPECT_THROW(MapDriftOf(teach.map, teach.truth, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vtrb::scenarios
