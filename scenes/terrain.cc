#include "scenes/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "robot/util/atomic_file.h"
#include "robot/util/check.h"
#include "robot/util/hash.h"

namespace vtrb::scenes {
namespace {

/// Uniform value in [-1, 1) at an integer lattice point.
double LatticeValue(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  const std::uint64_t h =
      Mix64(seed ^ Mix64(static_cast<std::uint64_t>(ix) * 0x632be59bd9b4e019ULL ^
                         Mix64(static_cast<std::uint64_t>(iy))));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/// Smooth (C1) value noise in [-1, 1) with unit lattice spacing.
double Noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double tx = smooth(x - fx);
  const double ty = smooth(y - fy);
  const double a = LatticeValue(ix, iy, seed) +
                   (LatticeValue(ix + 1, iy, seed) - LatticeValue(ix, iy, seed)) * tx;
  const double b = LatticeValue(ix, iy + 1, seed) +
                   (LatticeValue(ix + 1, iy + 1, seed) - LatticeValue(ix, iy + 1, seed)) * tx;
  return a + (b - a) * ty;
}

}  // namespace

TerrainGrid::TerrainGrid(const TerrainDescription& terrain, const Eigen::Vector2d& size_m,
                         std::uint64_t seed, const Eigen::Vector2d& centre_m)
    : size_m_(size_m), centre_m_(centre_m) {
  VTRB_CHECK(terrain.resolution_m > 0.0 && size_m.minCoeff() > 0.0);
  cols_ = static_cast<int>(std::ceil(size_m.x() / terrain.resolution_m)) + 1;
  rows_ = static_cast<int>(std::ceil(size_m.y() / terrain.resolution_m)) + 1;
  heights_.resize(static_cast<std::size_t>(rows_) * cols_, 0.0f);

  // Sum the octaves at every grid point, fading to flat near the edges.
  const std::uint64_t terrain_seed = Mix64(seed * 7 + 0x7e77a1);
  const double fade_m = std::min(15.0, 0.2 * size_m.minCoeff());
  auto fade = [&](double to_edge) {
    const double t = std::clamp(to_edge / fade_m, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
  };
  for (int r = 0; r < rows_; ++r) {
    const double ly = size_m.y() * r / (rows_ - 1);
    const double y = centre_m.y() - 0.5 * size_m.y() + ly;
    for (int c = 0; c < cols_; ++c) {
      const double lx = size_m.x() * c / (cols_ - 1);
      const double x = centre_m.x() - 0.5 * size_m.x() + lx;
      double h = 0.0;
      double amplitude = terrain.amplitude_m;
      double wavelength = terrain.wavelength_m;
      for (int o = 0; o < terrain.octaves; ++o) {
        h += amplitude * Noise(x / wavelength, y / wavelength, terrain_seed + 101 * o);
        amplitude *= 0.5;
        wavelength *= 0.5;
      }
      h *= fade(std::min(lx, size_m.x() - lx)) * fade(std::min(ly, size_m.y() - ly));
      heights_[static_cast<std::size_t>(r) * cols_ + c] = static_cast<float>(h);
    }
  }
  const auto [lo, hi] = std::minmax_element(heights_.begin(), heights_.end());
  min_ = std::min(0.0, double(*lo));  // the flat edge is part of the range
  max_ = std::max(0.0, double(*hi));
}

double TerrainGrid::HeightAt(double x, double y) const {
  // Grid coordinates; outside the grid the ground is at 0.
  const double gx = (x - centre_m_.x() + 0.5 * size_m_.x()) / size_m_.x() * (cols_ - 1);
  const double gy = (y - centre_m_.y() + 0.5 * size_m_.y()) / size_m_.y() * (rows_ - 1);
  if (gx < 0 || gy < 0 || gx > cols_ - 1 || gy > rows_ - 1) return 0.0;
  const int c = std::min(static_cast<int>(gx), cols_ - 2);
  const int r = std::min(static_cast<int>(gy), rows_ - 2);
  const double tx = gx - c;
  const double ty = gy - r;
  auto at = [&](int rr, int cc) { return double(heights_[std::size_t(rr) * cols_ + cc]); };
  const double a = at(r, c) + (at(r, c + 1) - at(r, c)) * tx;
  const double b = at(r + 1, c) + (at(r + 1, c + 1) - at(r + 1, c)) * tx;
  return a + (b - a) * ty;
}

Eigen::Vector2d TerrainGrid::GradientAt(double x, double y) const {
  const double h = 0.5 * size_m_.x() / (cols_ - 1);
  return {(HeightAt(x + h, y) - HeightAt(x - h, y)) / (2 * h),
          (HeightAt(x, y + h) - HeightAt(x, y - h)) / (2 * h)};
}

void TerrainGrid::WriteMujocoHeightfield(const std::filesystem::path& file) const {
  // Header, then the heights normalised to [0, 1].
  std::string bytes(8 + 4 * heights_.size(), '\0');
  const std::int32_t header[2] = {rows_, cols_};
  std::memcpy(bytes.data(), header, sizeof(header));
  const double range = std::max(max_ - min_, 1e-9);
  for (std::size_t i = 0; i < heights_.size(); ++i) {
    const float normalised = static_cast<float>((heights_[i] - min_) / range);
    std::memcpy(bytes.data() + 8 + 4 * i, &normalised, 4);
  }
  WriteFileAtomically(file, bytes);
}

}  // namespace vtrb::scenes
