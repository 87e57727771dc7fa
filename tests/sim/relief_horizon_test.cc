#include "sim/relief_horizon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robot/util/check.h"

namespace vtrb::sim {
namespace {

constexpr int kSize = 64;
constexpr float kColumn = 0.05f;  // tile widths
constexpr int kColumnRow = 32;
constexpr int kColumnCol = 40;

/// Flat ground with one raised texel.
std::vector<float> OneColumn() {
  std::vector<float> height(kSize * kSize, 0.f);
  height[kColumnRow * kSize + kColumnCol] = kColumn;
  return height;
}

/// The stored horizon of direction k at a texel of level 0, as a sine.
double Stored(const HorizonLevel& level, int row, int col, int k) {
  return level.rgba[k / 4][4 * (row * level.size_px + col) + k % 4] / 255.0;
}

/// The sine of the elevation at which a rise is seen over a distance (both in tile widths).
double SineOfRise(double rise, double distance) { return rise / std::hypot(rise, distance); }

TEST(ReliefHorizons, ColumnRisesAboveTheTexelsAroundItByItsElevation) {
  const std::vector<HorizonLevel> levels = ReliefHorizons(OneColumn(), kSize);
  const HorizonLevel& level = levels.front();
  const double quantum = 0.5 / 255.0;
  // Ten texels to the column's -u side: it stands in direction 0 (+u).
  EXPECT_NEAR(Stored(level, kColumnRow, kColumnCol - 10, 0), SineOfRise(kColumn, 10.0 / kSize),
              quantum);
  // Ten texels along the diagonal below (-u, -v): it stands in direction 1 (+u, +v).
  EXPECT_NEAR(Stored(level, kColumnRow - 10, kColumnCol - 10, 1),
              SineOfRise(kColumn, 10.0 * std::sqrt(2.0) / kSize), quantum);
  // Three texels to its +v side: in direction 6 (-v).
  EXPECT_NEAR(Stored(level, kColumnRow + 3, kColumnCol, 6), SineOfRise(kColumn, 3.0 / kSize),
              quantum);
  // The map tiles: looking away from the column (-u), it is met after the rest of the tile.
  EXPECT_NEAR(Stored(level, kColumnRow, kColumnCol - 10, 4),
              SineOfRise(kColumn, (kSize - 10.0) / kSize), quantum);
  // Off its lines nothing rises; the column itself sees a flat horizon all round.
  EXPECT_EQ(Stored(level, kColumnRow + 5, kColumnCol - 10, 0), 0.0);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(Stored(level, kColumnRow, kColumnCol, k), 0.0) << k;
}

TEST(ReliefHorizons, AgreesWithAWalkOverEveryTexelOfARandomRelief) {
  // Every texel ahead along each direction, over one tile, on a random relief.
  constexpr int kN = 32;
  std::mt19937 random(7);
  std::uniform_real_distribution<float> uniform(-0.02f, 0.02f);
  std::vector<float> height(kN * kN);
  for (float& h : height) h = uniform(random);
  const HorizonLevel level = ReliefHorizons(height, kN).front();
  const int steps[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  int compared = 0;
  for (int k = 0; k < 8; ++k) {
    for (int row = 0; row < kN; ++row) {
      for (int col = 0; col < kN; ++col) {
        double steepest = 0.0;
        for (int j = 1; j <= kN; ++j) {
          const int r = ((row + j * steps[k][1]) % kN + kN) % kN;
          const int c = ((col + j * steps[k][0]) % kN + kN) % kN;
          const double distance = j * std::hypot(steps[k][0], steps[k][1]) / kN;
          steepest = std::max(steepest, (height[r * kN + c] - height[row * kN + col]) / distance);
        }
        ASSERT_NEAR(Stored(level, row, col, k), steepest / std::hypot(1.0, steepest), 0.5 / 255.0)
            << "direction " << k << " at " << row << ", " << col;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 8 * kN * kN);
}

TEST(ReliefHorizons, FlatGroundHasAFlatHorizonEverywhere) {
  const std::vector<HorizonLevel> levels =
      ReliefHorizons(std::vector<float>(kSize * kSize, 0.01f), kSize);
  for (const HorizonLevel& level : levels) {
    for (const auto& half : level.rgba) {
      for (std::uint8_t v : half) ASSERT_EQ(v, 0);
    }
  }
}

TEST(ReliefHorizons, LevelsHalveDownToOneTexelOnTheMeanHeights) {
  const std::vector<HorizonLevel> levels = ReliefHorizons(OneColumn(), kSize);
  ASSERT_EQ(levels.size(), 7u);  // 64, 32, ..., 1
  for (std::size_t i = 0; i < levels.size(); ++i) {
    EXPECT_EQ(levels[i].size_px, kSize >> i);
    EXPECT_EQ(levels[i].rgba[0].size(), 4u * levels[i].size_px * levels[i].size_px);
    EXPECT_EQ(levels[i].rgba[1].size(), levels[i].rgba[0].size());
  }
  // Level 1: the column is a quarter as high over texels twice as wide.
  const HorizonLevel& level = levels[1];
  EXPECT_NEAR(Stored(level, kColumnRow / 2, kColumnCol / 2 - 5, 0),
              SineOfRise(kColumn / 4.0, 5.0 / (kSize / 2)), 0.5 / 255.0);
}

TEST(ReliefHorizons, RejectsAMapOfTheWrongSize) {
  EXPECT_THROW(ReliefHorizons(std::vector<float>(10, 0.f), 4), InvariantError);
}

}  // namespace
}  // namespace vtrb::sim
