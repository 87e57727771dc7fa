#include "robot/util/statistics.h"

#include <gtest/gtest.h>

namespace vtrb {
namespace {

TEST(Median, TheMiddleValueOrTheMeanOfTheTwoMiddleOnes) {
  EXPECT_EQ(Median(std::vector<double>{}), 0.0);
  EXPECT_EQ(Median(std::vector<double>{4.0}), 4.0);
  EXPECT_EQ(Median(std::vector<double>{9.0, 1.0, 5.0}), 5.0);
  EXPECT_EQ(Median(std::vector<double>{9.0, 1.0, 5.0, 2.0}), 3.5);
  EXPECT_EQ(Median(std::vector<double>{7.0, 7.0, 1.0, 7.0}), 7.0);
  // Integers are averaged as doubles (no integer division).
  EXPECT_EQ(Median(std::vector<int>{3, 1, 4, 2}), 2.5);
  EXPECT_EQ(Median(std::vector<int>{2147483647, 2147483647}), 2147483647.0);
}

}  // namespace
}  // namespace vtrb
