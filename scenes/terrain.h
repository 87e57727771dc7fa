#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace vtrb::scenes {

/// Rolling terrain: a sum of smooth seeded noise octaves, world frame (x east, y north, z up),
/// metres. An amplitude of 0 is flat ground at z = 0.
struct TerrainDescription {
  double amplitude_m = 0.0;    ///< heights stay within about +-amplitude_m
  double wavelength_m = 30.0;  ///< size of the largest hills
  double resolution_m = 0.5;   ///< grid spacing of the heightfield
  int octaves = 3;             ///< each octave halves the wavelength and the amplitude

  bool flat() const { return amplitude_m <= 0.0; }
};

/// Heights of a terrain sampled on a regular grid over a rectangle. Between grid points heights
/// are interpolated bilinearly, as the simulator's heightfield is. The relief fades to 0 over the
/// last metres before the rectangle's edge, so that the flat ground beyond meets it without a step.
class TerrainGrid {
 public:
  /// Samples `terrain` over a rectangle of `size_m` (full x and y lengths) centred on `centre_m`,
  /// with the world's `seed`.
  TerrainGrid(const TerrainDescription& terrain, const Eigen::Vector2d& size_m, std::uint64_t seed,
              const Eigen::Vector2d& centre_m = Eigen::Vector2d::Zero());

  /// Ground height at (x, y), metres; 0 outside the grid.
  double HeightAt(double x, double y) const;
  /// Gradient of the height at (x, y) (dz/dx, dz/dy), from central differences.
  Eigen::Vector2d GradientAt(double x, double y) const;

  int rows() const { return rows_; }  ///< along y
  int cols() const { return cols_; }  ///< along x
  const Eigen::Vector2d& size_m() const { return size_m_; }
  const Eigen::Vector2d& centre_m() const { return centre_m_; }
  double min_height() const { return min_; }
  double max_height() const { return max_; }

  /// Writes the grid in MuJoCo's binary heightfield format (int32 rows, int32 cols, then float32
  /// heights row by row from y = -size/2), normalised to [0, 1] as MuJoCo expects; the elevation
  /// range is max_height() - min_height(). Written atomically.
  void WriteMujocoHeightfield(const std::filesystem::path& file) const;

 private:
  Eigen::Vector2d size_m_;
  Eigen::Vector2d centre_m_;
  int rows_ = 0;
  int cols_ = 0;
  std::vector<float> heights_;  ///< row-major, row 0 at y = -size_m.y/2
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace vtrb::scenes
