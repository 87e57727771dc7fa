#include "sim/relief_horizon.h"

#include <algorithm>
#include <cmath>

#include "robot/util/check.h"

namespace vtrb::sim {
namespace {

// Texel steps of the eight directions, k * 45 degrees from +u (columns) towards +v (rows).
constexpr std::array<std::array<int, 2>, 8> kSteps{
    {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};

/// One mip level's horizons. Along each direction the texels form closed lines round the tiling
/// map (rows, columns or diagonals, `size` texels each). Walking a line backwards over two turns
/// while keeping the upper convex hull of the heights ahead, the hull's nearest point is the
/// steepest rise seen from the texel: linear time per line. Heights more than one turn ahead are
/// copies of nearer ones and rise no more steeply.
HorizonLevel Horizons(const std::vector<float>& height, int size) {
  HorizonLevel level;
  level.size_px = size;
  const std::size_t texels = static_cast<std::size_t>(size) * size;
  level.rgba[0].assign(4 * texels, 0);
  level.rgba[1].assign(4 * texels, 0);
  std::vector<std::size_t> line(size);  // texel indices along a line
  struct Point {
    double x, h;
  };
  std::vector<Point> hull;
  for (int k = 0; k < 8; ++k) {
    const int dc = kSteps[k][0];
    const int dr = kSteps[k][1];
    const double step = std::hypot(dc, dr) / size;  // tile widths
    for (int start = 0; start < size; ++start) {
      // A row's line starts at its first texel, any other at a texel of the first row.
      int row = dr == 0 ? start : 0;
      int col = dr == 0 ? 0 : start;
      for (int i = 0; i < size; ++i) {
        line[i] = static_cast<std::size_t>(row) * size + col;
        row = (row + dr + size) % size;
        col = (col + dc + size) % size;
      }
      hull.clear();
      for (int i = 2 * size - 1; i >= 0; --i) {
        const Point p{i * step, height[line[i % size]]};
        const auto slope = [&](const Point& q) { return (q.h - p.h) / (q.x - p.x); };
        while (hull.size() >= 2 && slope(hull.back()) <= slope(hull[hull.size() - 2])) {
          hull.pop_back();
        }
        if (i < size && !hull.empty()) {
          // sin(atan(slope)), at least 0: a flat horizon where everything ahead is lower.
          const double rise = std::max(slope(hull.back()), 0.0);
          const double sine = rise / std::sqrt(1.0 + rise * rise);
          level.rgba[k / 4][4 * line[i] + k % 4] =
              static_cast<std::uint8_t>(std::lround(sine * 255.0));
        }
        hull.push_back(p);
      }
    }
  }
  return level;
}

}  // namespace

std::vector<HorizonLevel> ReliefHorizons(const std::vector<float>& height, int size_px) {
  VTRB_CHECK(size_px >= 1);
  VTRB_CHECK(height.size() == static_cast<std::size_t>(size_px) * size_px);
  std::vector<HorizonLevel> levels;
  std::vector<float> level_height = height;
  for (int size = size_px;; size /= 2) {
    levels.push_back(Horizons(level_height, size));
    if (size == 1) break;
    // The next level's heights: the means of 2 x 2 texels (an odd last row or column is dropped).
    const int next = size / 2;
    std::vector<float> coarser(static_cast<std::size_t>(next) * next);
    for (int row = 0; row < next; ++row) {
      for (int col = 0; col < next; ++col) {
        const auto h = [&](int r, int c) {
          return level_height[static_cast<std::size_t>(2 * row + r) * size + 2 * col + c];
        };
        coarser[static_cast<std::size_t>(row) * next + col] =
            0.25f * (h(0, 0) + h(0, 1) + h(1, 0) + h(1, 1));
      }
    }
    level_height = std::move(coarser);
  }
  return levels;
}

}  // namespace vtrb::sim
