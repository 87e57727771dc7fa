#include "scenes/textures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "robot/check.h"
#include "robot/hash.h"

namespace vtrb::scenes {
namespace {

/// Uniform value in [0, 1) at an integer lattice point.
double Hash01(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  const std::uint64_t h =
      Mix64(seed ^ Mix64(static_cast<std::uint64_t>(ix) * 0x632be59bd9b4e019ULL ^
                         Mix64(static_cast<std::uint64_t>(iy))));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

std::int64_t Wrap(std::int64_t i, std::int64_t period) { return ((i % period) + period) % period; }

double Smooth(double t) { return t * t * (3.0 - 2.0 * t); }

/// Periodic value noise in [0, 1): `cells_x` by `cells_y` lattice cells across the unit square,
/// wrapping at its edges (so the texture tiles).
double ValueNoise(double x, double y, int cells_x, int cells_y, std::uint64_t seed) {
  const double fx = x * cells_x;
  const double fy = y * cells_y;
  const auto ix = static_cast<std::int64_t>(std::floor(fx));
  const auto iy = static_cast<std::int64_t>(std::floor(fy));
  const double tx = Smooth(fx - ix);
  const double ty = Smooth(fy - iy);
  auto at = [&](std::int64_t i, std::int64_t j) {
    return Hash01(Wrap(i, cells_x), Wrap(j, cells_y), seed);
  };
  const double a = at(ix, iy) + (at(ix + 1, iy) - at(ix, iy)) * tx;
  const double b = at(ix, iy + 1) + (at(ix + 1, iy + 1) - at(ix, iy + 1)) * tx;
  return a + (b - a) * ty;
}

/// Isotropic periodic value noise.
double ValueNoise(double x, double y, int cells, std::uint64_t seed) {
  return ValueNoise(x, y, cells, cells, seed);
}

/// Fractal sum of value noise over `octaves`, starting at `cells` lattice cells; result in [0, 1).
double Fbm(double x, double y, int cells, int octaves, std::uint64_t seed) {
  double sum = 0.0;
  double amplitude = 0.5;
  double total = 0.0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * ValueNoise(x, y, cells << o, seed + 977 * o);
    total += amplitude;
    amplitude *= 0.5;
  }
  return sum / total;
}

/// Distance to the nearest and second-nearest feature point of a periodic cellular (Worley)
/// pattern, in cell units, and the id of the nearest cell.
struct Cellular {
  double f1;
  double f2;
  std::uint64_t id;
};
Cellular Worley(double x, double y, int cells, std::uint64_t seed) {
  const double fx = x * cells;
  const double fy = y * cells;
  const auto ix = static_cast<std::int64_t>(std::floor(fx));
  const auto iy = static_cast<std::int64_t>(std::floor(fy));
  Cellular best{1e9, 1e9, 0};
  for (std::int64_t j = iy - 1; j <= iy + 1; ++j) {
    for (std::int64_t i = ix - 1; i <= ix + 1; ++i) {
      const std::int64_t wi = Wrap(i, cells);
      const std::int64_t wj = Wrap(j, cells);
      const double px = i + Hash01(wi, wj, seed);
      const double py = j + Hash01(wi, wj, seed + 1);
      const double d = std::hypot(px - fx, py - fy);
      if (d < best.f1) {
        best.f2 = best.f1;
        best.f1 = d;
        best.id = static_cast<std::uint64_t>(wj * cells + wi);
      } else if (d < best.f2) {
        best.f2 = d;
      }
    }
  }
  return best;
}

using Rgb = std::array<double, 3>;

Rgb Lerp(const Rgb& a, const Rgb& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}

Rgb Scale(const Rgb& c, double s) { return {c[0] * s, c[1] * s, c[2] * s}; }

/// Colour of one texel at (x, y) in [0, 1)^2.
Rgb Shade(TextureKind kind, double x, double y, std::uint64_t seed) {
  switch (kind) {
    case TextureKind::kGrass: {
      // Patches of lush and dry grass, with fine blade streaks and dark gaps between tufts.
      const double patch = Fbm(x, y, 4, 3, seed);
      const double blades =
          ValueNoise(x, y + 0.03 * ValueNoise(x, y, 16, seed + 5), 128, 24, seed + 1);
      const double tufts = Fbm(x, y, 24, 3, seed + 2);
      Rgb c = Lerp({0.16, 0.36, 0.08}, {0.42, 0.50, 0.18}, patch * 1.4 - 0.2);
      c = Scale(c, 0.55 + 0.6 * blades * tufts + 0.25 * tufts);
      return c;
    }
    case TextureKind::kDirt: {
      const double base = Fbm(x, y, 6, 5, seed);
      const Cellular pebbles = Worley(x, y, 40, seed + 3);
      Rgb c = Lerp({0.30, 0.22, 0.14}, {0.52, 0.42, 0.30}, base * 1.3 - 0.15);
      if (pebbles.f1 < 0.22) c = Lerp(c, {0.62, 0.58, 0.52}, 0.6);
      return c;
    }
    case TextureKind::kGravel: {
      // Stones of varied grey-brown with dark seams.
      const Cellular stones = Worley(x, y, 48, seed);
      const double tone = Hash01(static_cast<std::int64_t>(stones.id), 7, seed + 1);
      Rgb c = Lerp({0.36, 0.34, 0.31}, {0.70, 0.66, 0.60}, tone);
      c = Scale(c, 0.75 + 0.4 * Fbm(x, y, 64, 2, seed + 2));
      const double seam = std::clamp((stones.f2 - stones.f1) * 6.0, 0.0, 1.0);
      return Scale(c, 0.35 + 0.65 * seam);
    }
    case TextureKind::kAsphalt: {
      const double speckle =
          Hash01(static_cast<std::int64_t>(x * 1024), static_cast<std::int64_t>(y * 1024), seed);
      const double stains = Fbm(x, y, 4, 4, seed + 1);
      const Cellular grit = Worley(x, y, 96, seed + 2);
      double g = 0.16 + 0.10 * stains + 0.12 * (speckle > 0.93 ? 1.0 : speckle * 0.3);
      if (grit.f1 < 0.18) g += 0.10;
      return {g, g, g * 1.03};
    }
    case TextureKind::kConcrete: {
      const double base = Fbm(x, y, 8, 5, seed);
      const double pores =
          Hash01(static_cast<std::int64_t>(x * 512), static_cast<std::int64_t>(y * 512), seed + 1);
      // Expansion joints in the middle of the tile's quarters, away from its wrap-around edges.
      const double joint =
          (std::fmod(x * 4.0 + 0.5, 1.0) < 0.02 || std::fmod(y * 4.0 + 0.5, 1.0) < 0.02) ? 0.6
                                                                                         : 1.0;
      const double g = (0.50 + 0.25 * base - (pores > 0.97 ? 0.15 : 0.0)) * joint;
      return {g, g * 0.98, g * 0.94};
    }
    case TextureKind::kBrick: {
      // Running bond: 8 courses, 4 bricks per course, offset by half a brick every other course.
      const int course = static_cast<int>(std::floor(y * 8.0 + 0.5)) % 8;
      const double shifted = x * 4.0 + (course % 2 == 0 ? 0.25 : 0.75);
      const int brick = static_cast<int>(std::floor(shifted));
      const double bx = shifted - brick;
      const double by = std::fmod(y * 8.0 + 0.5, 1.0);
      const bool mortar = bx < 0.05 || by < 0.1;
      if (mortar) return Scale({0.72, 0.70, 0.64}, 0.8 + 0.3 * Fbm(x, y, 64, 2, seed));
      const double tone = Hash01(brick % 4, course, seed + 1);
      Rgb c = Lerp({0.45, 0.15, 0.10}, {0.70, 0.34, 0.22}, tone);
      return Scale(c, 0.75 + 0.45 * Fbm(x, y, 32, 3, seed + 2));
    }
    case TextureKind::kBark: {
      // Vertical furrows: noise stretched along y.
      const double warp = 0.1 * ValueNoise(x, y, 8, seed + 3);
      const double ridges = 0.6 * ValueNoise(x + warp, y, 24, 3, seed) +
                            0.4 * ValueNoise(x + warp, y, 48, 6, seed + 4);
      const double furrow = std::pow(std::abs(std::sin(ridges * 18.0)), 0.5);
      Rgb c = Lerp({0.16, 0.11, 0.07}, {0.46, 0.36, 0.26}, furrow);
      return Scale(c, 0.8 + 0.3 * Fbm(x, y, 64, 2, seed + 1));
    }
    case TextureKind::kFoliage: {
      // Clusters of leaves: cellular blobs lit on one side, dark holes between them.
      const Cellular leaves = Worley(x, y, 32, seed);
      const double tone = Hash01(static_cast<std::int64_t>(leaves.id), 3, seed + 1);
      Rgb c = Lerp({0.07, 0.20, 0.05}, {0.30, 0.48, 0.14}, tone);
      const double edge = std::clamp(1.0 - leaves.f1 * 1.3, 0.0, 1.0);
      return Scale(c, 0.25 + 0.9 * edge);
    }
    case TextureKind::kMetal: {
      const double brushed = ValueNoise(x, y, 256, 4, seed);
      const double wear = Fbm(x, y, 8, 4, seed + 1);
      const double g = 0.40 + 0.18 * brushed + 0.25 * wear;
      return {g, g, g * 1.02};
    }
    case TextureKind::kFacade: {
      // Concrete panels with two by two windows per tile: dark glass with a sky reflection that
      // brightens upwards, framed, each pane a little different.
      const double wx = std::fmod(x * 2.0, 1.0);
      const double wy = std::fmod(y * 2.0, 1.0);
      const int pane = static_cast<int>(x * 2.0) + 2 * static_cast<int>(y * 2.0);
      const bool frame = wx > 0.22 && wx < 0.78 && wy > 0.25 && wy < 0.80;
      const bool glass = wx > 0.25 && wx < 0.75 && wy > 0.28 && wy < 0.77;
      if (glass) {
        const double tone = Hash01(pane, 11, seed);
        const double reflection = 0.6 * (wy - 0.28) / 0.49 + 0.25 * Fbm(x, y, 16, 2, seed + 3);
        return Lerp({0.08, 0.10, 0.13}, {0.40, 0.46, 0.52}, 0.5 * tone + 0.5 * reflection);
      }
      if (frame) return {0.20, 0.20, 0.21};
      // Panel joints run mid-tile, away from the wrap-around edges.
      const double panel =
          (std::fmod(y * 4.0 + 0.5, 1.0) < 0.03 || std::abs(wx - 0.5) < 0.008) ? 0.7 : 1.0;
      const double g = (0.55 + 0.2 * Fbm(x, y, 12, 4, seed + 1)) * panel;
      return {g, g * 0.97, g * 0.92};
    }
    case TextureKind::kStone: {
      // Grey rock with cracks along cell edges and patches of lichen.
      const Cellular cracks = Worley(x, y, 10, seed);
      const double base = Fbm(x, y, 8, 5, seed + 1);
      Rgb c = Lerp({0.30, 0.29, 0.27}, {0.62, 0.60, 0.56}, base * 1.3 - 0.15);
      const double lichen = Fbm(x, y, 6, 3, seed + 2);
      if (lichen > 0.62) c = Lerp(c, {0.55, 0.58, 0.30}, (lichen - 0.62) * 4.0);
      const double crack = std::clamp((cracks.f2 - cracks.f1) * 10.0, 0.0, 1.0);
      return Scale(c, 0.45 + 0.55 * crack);
    }
    case TextureKind::kPaint: {
      // Near-white paint, worn through in spots to the dark surface underneath.
      const double wear = Fbm(x, y, 16, 4, seed);
      const double grit =
          Hash01(static_cast<std::int64_t>(x * 512), static_cast<std::int64_t>(y * 512), seed + 1);
      if (wear > 0.68 || grit > 0.985) return {0.22, 0.22, 0.23};
      const double g = 0.82 + 0.15 * Fbm(x, y, 32, 2, seed + 2);
      return {g, g, g * 0.98};
    }
  }
  return {1.0, 0.0, 1.0};
}

}  // namespace

namespace {

/// Every kind with its name, in declaration order: the one place that pairs them.
constexpr std::array<std::pair<TextureKind, std::string_view>, 12> kTextureNames = {{
    {TextureKind::kGrass, "grass"},
    {TextureKind::kDirt, "dirt"},
    {TextureKind::kGravel, "gravel"},
    {TextureKind::kAsphalt, "asphalt"},
    {TextureKind::kConcrete, "concrete"},
    {TextureKind::kBrick, "brick"},
    {TextureKind::kBark, "bark"},
    {TextureKind::kFoliage, "foliage"},
    {TextureKind::kMetal, "metal"},
    {TextureKind::kFacade, "facade"},
    {TextureKind::kStone, "stone"},
    {TextureKind::kPaint, "paint"},
}};

}  // namespace

const std::vector<TextureKind>& AllTextureKinds() {
  static const std::vector<TextureKind> kinds = [] {
    std::vector<TextureKind> all;
    for (const auto& [kind, name] : kTextureNames) all.push_back(kind);
    return all;
  }();
  return kinds;
}

std::string_view TextureName(TextureKind kind) {
  for (const auto& [k, name] : kTextureNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

std::optional<TextureKind> TextureFromName(std::string_view name) {
  for (const auto& [kind, kind_name] : kTextureNames) {
    if (kind_name == name) return kind;
  }
  return std::nullopt;
}

robot::RgbImage MakeTexture(TextureKind kind, int size_px, std::uint64_t seed) {
  VTRB_CHECK(size_px >= 8 && size_px <= 4096);
  robot::RgbImage image(size_px, size_px);
  const std::uint64_t kind_seed = Mix64(seed * 131 + static_cast<std::uint64_t>(kind));
  // Shade every texel at its centre and quantise to 8 bits.
  for (int row = 0; row < size_px; ++row) {
    std::uint8_t* out = image.Row(row);
    const double y = (row + 0.5) / size_px;
    for (int col = 0; col < size_px; ++col) {
      const double x = (col + 0.5) / size_px;
      const Rgb c = Shade(kind, x, y, kind_seed);
      for (int k = 0; k < 3; ++k) {
        out[3 * col + k] =
            static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
      }
    }
  }
  return image;
}

}  // namespace vtrb::scenes
