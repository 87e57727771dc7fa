// Horizon maps of a surface's relief: how high the relief around each texel rises, by direction.

#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vtrb::sim {

/// The horizon of a tiling height field in eight directions around every texel (horizon
/// mapping: Max, "Horizon mapping: shadows for bump-mapped surfaces", The Visual Computer 4, 1988;
/// Sloan and Cohen, "Interactive horizon mapping", EGWR 2000). A light at an elevation above a
/// texel's horizon in its azimuth reaches the texel; one below it is shadowed by the relief.
///
/// Direction k points at azimuth k * 45 degrees in the texture's plane, from +u (columns) towards
/// +v (rows). A horizon is the largest elevation atan(rise / distance), in [0, 90] degrees, at
/// which the relief in that direction shows above the texel, over up to one tile.
struct HorizonLevel {
  int size_px = 0;  ///< texels across this mip level
  /// The sines of the horizons of directions 0 to 3 and 4 to 7 as RGBA, 8 bits each (0: flat,
  /// 255: straight up), so that a shader compares them with a unit light direction's z.
  std::array<std::vector<std::uint8_t>, 2> rgba;
};

/// Horizon maps of `height` (size_px x size_px texels, rows along v, heights in tile widths) for
/// each mip level from size_px down to 1 texel; level L's heights are the 2 x 2 means of level
/// L - 1's, as a box-filtered mip chain of the height map would give.
std::vector<HorizonLevel> ReliefHorizons(const std::vector<float>& height, int size_px);

}  // namespace vtrb::sim
