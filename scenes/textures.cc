#include "scenes/textures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "robot/util/check.h"
#include "robot/util/hash.h"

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

/// A dome of unit height over `t` in [0, 1]: 0 at 0, rising steeply, flat on top at 1.
double Dome(double t) { return t * (2.0 - t); }

/// Distance to the nearest and second-nearest feature point of a periodic cellular (Worley)
/// pattern, in cell units, and the id of the nearest cell.
struct Cellular {
  double f1;
  double f2;
  std::uint64_t id;
  double dx;  ///< the point less the nearest feature point, cell units
  double dy;
};
Cellular Worley(double x, double y, int cells, std::uint64_t seed) {
  const double fx = x * cells;
  const double fy = y * cells;
  const auto ix = static_cast<std::int64_t>(std::floor(fx));
  const auto iy = static_cast<std::int64_t>(std::floor(fy));
  Cellular best{1e9, 1e9, 0, 0.0, 0.0};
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
        best.dx = fx - px;
        best.dy = fy - py;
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

// Amplitudes of the relief, metres at the kind's nominal tile size (the table in textures.h).
constexpr double kGrassTuftM = 0.04;           // clumps over the gaps between them
constexpr double kGrassBladeM = 0.03;          // blades within a clump
constexpr double kDirtClodM = 0.02;            // clods and hollows of the soil
constexpr double kDirtPebbleM = 0.006;         // pebbles out of the soil
constexpr double kGravelStoneM = 0.012;        // stones over their seams
constexpr double kGravelGrainM = 0.0015;       // grain of a stone's face
constexpr double kAsphaltAggregateM = 0.0025;  // aggregate out of the binder
constexpr double kAsphaltFinesM = 0.0005;      // fine grains
constexpr double kConcreteSwellM = 0.003;      // trowelled swell
constexpr double kConcreteJointM = 0.006;      // depth of the expansion joints
constexpr double kConcretePoreM = 0.001;       // depth of the pores
constexpr double kBrickMortarM = 0.01;         // recess of the mortar behind the faces
constexpr double kBrickGrainM = 0.0015;        // grain of faces and mortar
constexpr double kBrickBevelM = 0.004;         // width of a brick's rounded edge
constexpr double kBarkGrooveM = 0.008;         // depth of the furrows
constexpr double kBarkGrainM = 0.001;          // grain of the plates
constexpr double kFoliageClumpM = 0.04;        // leaf clumps over the holes between them
constexpr double kMetalDentM = 0.003;          // dents and bulges of the sheet
constexpr double kMetalBrushM = 0.00003;       // brushing's streaks
constexpr double kFacadeFrameM = 0.02;         // recess of the window frames (capped)
constexpr double kFacadeGlassM = 0.03;         // recess of the glass (capped)
constexpr double kFacadeBevelM = 0.015;        // width of the reveals' rounded steps
constexpr double kFacadeJointM = 0.006;        // depth of the panel joints
constexpr double kFacadeSwellM = 0.002;        // swell of the cast panels
constexpr double kStoneFacetSlope = 0.1;       // largest tilt of a facet (rise over run)
constexpr double kStoneCrackM = 0.008;         // depth of the cracks
constexpr double kStoneWeatherM = 0.02;        // pale rock weathered proud
constexpr double kStoneLichenM = 0.001;        // lichen crust
constexpr double kPaintLayerM = 0.001;         // thickness of the paint
constexpr double kPaintGrainM = 0.0002;        // grain of its surface

/// What one texel at (x, y) in [0, 1)^2 shows: its colour, the height of its relief (metres at the
/// kind's nominal tile size, positive raised; only differences matter, the tile's mean is removed
/// later) and its perceptual roughness.
struct Texel {
  Rgb colour;
  double height_m;
  double roughness;
};

/// Parabolic cap of unit height over a disc: 1 at its centre, 0 from `radius` on, with a finite
/// slope at its rim (so that the relief's slopes converge as the texture's resolution grows).
double Cap(double distance, double radius) {
  const double r = distance / radius;
  return r < 1.0 ? 1.0 - r * r : 0.0;
}

/// A rounded rise from 0 at `distance` 0 to 1 from `width` on (smoothstep).
double Rise(double distance, double width) {
  return Smooth(std::clamp(distance / width, 0.0, 1.0));
}

/// Depth profile of a rounded groove `width` wide: 1 at its middle, 0 at its edges and outside.
double Groove(double t, double width) {
  return t >= 0.0 && t < width ? std::sin(std::numbers::pi * t / width) : 0.0;
}

/// Patches of lush and dry grass, with fine blade streaks and dark gaps between tufts.
Texel GrassTexel(double x, double y, std::uint64_t seed) {
  const double patch = Fbm(x, y, 4, 3, seed);
  const double blades = ValueNoise(x, y + 0.03 * ValueNoise(x, y, 16, seed + 5), 128, 24, seed + 1);
  const double tufts = Fbm(x, y, 24, 3, seed + 2);
  Rgb c = Lerp({0.16, 0.36, 0.08}, {0.42, 0.50, 0.18}, patch * 1.4 - 0.2);
  c = Scale(c, 0.55 + 0.6 * blades * tufts + 0.25 * tufts);
  // Relief: clumps stand up where the tufts are bright, blades within them; the dark gaps
  // between tufts are low.
  const double height = kGrassTuftM * tufts + kGrassBladeM * blades * tufts;
  return {c, height, 0.7};
}

/// A texel of dirt at (x, y) of the tile.
Texel DirtTexel(double x, double y, std::uint64_t seed) {
  const double base = Fbm(x, y, 6, 5, seed);
  const Cellular pebbles = Worley(x, y, 40, seed + 3);
  Rgb c = Lerp({0.30, 0.22, 0.14}, {0.52, 0.42, 0.30}, base * 1.3 - 0.15);
  if (pebbles.f1 < 0.22) c = Lerp(c, {0.62, 0.58, 0.52}, 0.6);
  // Relief: lighter, drier clods a little higher; pebbles are caps over their pale discs.
  const double height = kDirtClodM * base + kDirtPebbleM * Cap(pebbles.f1, 0.22);
  return {c, height, 0.95};
}

/// Stones of varied grey-brown with dark seams.
Texel GravelTexel(double x, double y, std::uint64_t seed) {
  const Cellular stones = Worley(x, y, 48, seed);
  const double tone = Hash01(static_cast<std::int64_t>(stones.id), 7, seed + 1);
  Rgb c = Lerp({0.36, 0.34, 0.31}, {0.70, 0.66, 0.60}, tone);
  const double grain = Fbm(x, y, 64, 2, seed + 2);
  c = Scale(c, 0.75 + 0.4 * grain);
  const double seam = std::clamp((stones.f2 - stones.f1) * 6.0, 0.0, 1.0);
  // Relief: each stone a dome that falls to the seams, some stones standing higher than
  // others, with a fine grain on their faces.
  const double stand = 0.6 + 0.4 * Hash01(static_cast<std::int64_t>(stones.id), 13, seed + 1);
  const double dome = Dome(std::clamp((stones.f2 - stones.f1) / 0.7, 0.0, 1.0));
  const double height = kGravelStoneM * stand * dome + kGravelGrainM * grain;
  return {Scale(c, 0.35 + 0.65 * seam), height, 0.8};
}

/// A texel of asphalt at (x, y) of the tile.
Texel AsphaltTexel(double x, double y, std::uint64_t seed) {
  const double speckle =
      Hash01(static_cast<std::int64_t>(x * 1024), static_cast<std::int64_t>(y * 1024), seed);
  const double stains = Fbm(x, y, 4, 4, seed + 1);
  const Cellular grit = Worley(x, y, 96, seed + 2);
  double g = 0.16 + 0.10 * stains + 0.12 * (speckle > 0.93 ? 1.0 : speckle * 0.3);
  if (grit.f1 < 0.18) g += 0.10;
  // Relief: the pale aggregate stands out of the binder as caps, the bright fines as
  // grains; the aggregate's tops are polished by tyres.
  const double height = kAsphaltAggregateM * Cap(grit.f1, 0.18) +
                        kAsphaltFinesM * (speckle > 0.93 ? 1.0 : speckle * 0.3);
  return {{g, g, g * 1.03}, height, grit.f1 < 0.18 ? 0.75 : 0.9};
}

/// A texel of concrete at (x, y) of the tile.
Texel ConcreteTexel(double x, double y, std::uint64_t seed) {
  const double base = Fbm(x, y, 8, 5, seed);
  const double pores =
      Hash01(static_cast<std::int64_t>(x * 512), static_cast<std::int64_t>(y * 512), seed + 1);
  // Expansion joints in the middle of the tile's quarters, away from its wrap-around edges.
  const double joint_x = std::fmod(x * 4.0 + 0.5, 1.0);
  const double joint_y = std::fmod(y * 4.0 + 0.5, 1.0);
  const double joint = (joint_x < 0.02 || joint_y < 0.02) ? 0.6 : 1.0;
  const double g = (0.50 + 0.25 * base - (pores > 0.97 ? 0.15 : 0.0)) * joint;
  // Relief: rounded grooves along the joints, pits at the pores, a gentle trowelled swell.
  const double groove = std::max(Groove(joint_x, 0.02), Groove(joint_y, 0.02));
  const double height =
      kConcreteSwellM * base - kConcreteJointM * groove - (pores > 0.97 ? kConcretePoreM : 0.0);
  return {{g, g * 0.98, g * 0.94}, height, 0.9};
}

/// A texel of brick at (x, y) of the tile.
Texel BrickTexel(double x, double y, std::uint64_t seed) {
  const double tile_m = NominalTileMetres(TextureKind::kBrick);

  // Running bond: 8 courses, 4 bricks per course, offset by half a brick every other course.
  const int course = static_cast<int>(std::floor(y * 8.0 + 0.5)) % 8;
  const double shifted = x * 4.0 + (course % 2 == 0 ? 0.25 : 0.75);
  const int brick = static_cast<int>(std::floor(shifted));
  const double bx = shifted - brick;
  const double by = std::fmod(y * 8.0 + 0.5, 1.0);
  const bool mortar = bx < 0.05 || by < 0.1;
  if (mortar) {
    // Relief: the mortar lies recessed behind the bricks' faces, slightly rough.
    const double sand = Fbm(x, y, 64, 2, seed);
    return {Scale({0.72, 0.70, 0.64}, 0.8 + 0.3 * sand), -kBrickMortarM + kBrickGrainM * sand,
            0.95};
  }
  const double tone = Hash01(brick % 4, course, seed + 1);
  Rgb c = Lerp({0.45, 0.15, 0.10}, {0.70, 0.34, 0.22}, tone);
  const double mottle = Fbm(x, y, 32, 3, seed + 2);
  // Relief: each brick's face, its edges rounded down to the mortar over a few millimetres.
  const double to_mortar_m = std::min((bx - 0.05) * 0.25 * tile_m, (1.0 - bx) * 0.25 * tile_m);
  const double to_course_m = std::min((by - 0.1) * 0.125 * tile_m, (1.0 - by) * 0.125 * tile_m);
  const double edge = Rise(std::min(to_mortar_m, to_course_m), kBrickBevelM);
  const double height = -kBrickMortarM * (1.0 - edge) + kBrickGrainM * mottle;
  return {Scale(c, 0.75 + 0.45 * mottle), height, 0.85};
}

/// Vertical furrows: noise stretched along y.
Texel BarkTexel(double x, double y, std::uint64_t seed) {
  const double warp = 0.1 * ValueNoise(x, y, 8, seed + 3);
  const double ridges =
      0.6 * ValueNoise(x + warp, y, 24, 3, seed) + 0.4 * ValueNoise(x + warp, y, 48, 6, seed + 4);
  const double wave = std::abs(std::sin(ridges * 18.0));
  const double furrow = std::pow(wave, 0.5);
  Rgb c = Lerp({0.16, 0.11, 0.07}, {0.46, 0.36, 0.26}, furrow);
  const double grain = Fbm(x, y, 64, 2, seed + 1);
  // Relief: V-shaped grooves along the dark furrows between the raised plates.
  const double height = kBarkGrooveM * wave + kBarkGrainM * grain;
  return {Scale(c, 0.8 + 0.3 * grain), height, 0.9};
}

/// Clusters of leaves: cellular blobs lit on one side, dark holes between them.
Texel FoliageTexel(double x, double y, std::uint64_t seed) {
  const Cellular leaves = Worley(x, y, 32, seed);
  const double tone = Hash01(static_cast<std::int64_t>(leaves.id), 3, seed + 1);
  Rgb c = Lerp({0.07, 0.20, 0.05}, {0.30, 0.48, 0.14}, tone);
  const double edge = std::clamp(1.0 - leaves.f1 * 1.3, 0.0, 1.0);
  // Relief: each clump a dome over its bright blob, the holes between clumps deep.
  const double height = kFoliageClumpM * Dome(edge);
  return {Scale(c, 0.25 + 0.9 * edge), height, 0.6};
}

/// A texel of metal at (x, y) of the tile.
Texel MetalTexel(double x, double y, std::uint64_t seed) {
  const double brushed = ValueNoise(x, y, 256, 4, seed);
  const double wear = Fbm(x, y, 8, 4, seed + 1);
  const double g = 0.40 + 0.18 * brushed + 0.25 * wear;
  // Relief: shallow dents and bulges of the sheet (pale, scuffed where it stands out) and
  // the brushing's streaks; polished where worn.
  const double height = kMetalDentM * wear + kMetalBrushM * brushed;
  return {{g, g, g * 1.02}, height, 0.5 - 0.3 * wear};
}

/// A texel of facade at (x, y) of the tile.
Texel FacadeTexel(double x, double y, std::uint64_t seed) {
  const double tile_m = NominalTileMetres(TextureKind::kFacade);

  // Concrete panels with two by two windows per tile: dark glass with a sky reflection that
  // brightens upwards, framed, each pane a little different.
  const double wx = std::fmod(x * 2.0, 1.0);
  const double wy = std::fmod(y * 2.0, 1.0);
  const int pane = static_cast<int>(x * 2.0) + 2 * static_cast<int>(y * 2.0);
  const bool frame = wx > 0.22 && wx < 0.78 && wy > 0.25 && wy < 0.80;
  const bool glass = wx > 0.25 && wx < 0.75 && wy > 0.28 && wy < 0.77;
  // Relief of the window: the frame and, deeper, the glass stand back from the wall; each
  // step rounded over a bevel (distances in metres within the window's cell).
  const double cell_m = 0.5 * tile_m;
  const double in_frame_m =
      cell_m * std::min(std::min(wx - 0.22, 0.78 - wx), std::min(wy - 0.25, 0.80 - wy));
  const double in_glass_m =
      cell_m * std::min(std::min(wx - 0.25, 0.75 - wx), std::min(wy - 0.28, 0.77 - wy));
  const double recess = -kFacadeFrameM * Rise(in_frame_m, kFacadeBevelM) -
                        (kFacadeGlassM - kFacadeFrameM) * Rise(in_glass_m, kFacadeBevelM);
  if (glass) {
    const double tone = Hash01(pane, 11, seed);
    const double reflection = 0.6 * (wy - 0.28) / 0.49 + 0.25 * Fbm(x, y, 16, 2, seed + 3);
    return {Lerp({0.08, 0.10, 0.13}, {0.40, 0.46, 0.52}, 0.5 * tone + 0.5 * reflection), recess,
            0.1};
  }
  if (frame) return {{0.20, 0.20, 0.21}, recess, 0.45};
  // Panel joints run mid-tile, away from the wrap-around edges.
  const double joint_y = std::fmod(y * 4.0 + 0.5, 1.0);
  const double panel = (joint_y < 0.03 || std::abs(wx - 0.5) < 0.008) ? 0.7 : 1.0;
  const double swell = Fbm(x, y, 12, 4, seed + 1);
  const double g = (0.55 + 0.2 * swell) * panel;
  // Relief of the wall: rounded grooves along the panel joints, a gentle swell of the cast
  // concrete.
  const double groove = std::max(Groove(joint_y, 0.03), Groove(wx - 0.492, 0.016));
  const double height = recess - kFacadeJointM * groove + kFacadeSwellM * swell;
  return {{g, g * 0.97, g * 0.92}, height, 0.85};
}

/// A texel of stone at (x, y) of the tile.
Texel StoneTexel(double x, double y, std::uint64_t seed) {
  const double tile_m = NominalTileMetres(TextureKind::kStone);

  // Grey rock with cracks along cell edges and patches of lichen.
  const Cellular cracks = Worley(x, y, 10, seed);
  const double base = Fbm(x, y, 8, 5, seed + 1);
  Rgb c = Lerp({0.30, 0.29, 0.27}, {0.62, 0.60, 0.56}, base * 1.3 - 0.15);
  const double lichen = Fbm(x, y, 6, 3, seed + 2);
  if (lichen > 0.62) c = Lerp(c, {0.55, 0.58, 0.30}, (lichen - 0.62) * 4.0);
  const double crack = std::clamp((cracks.f2 - cracks.f1) * 10.0, 0.0, 1.0);
  // Relief: each cell a facet tilted its own way, meeting the others in the cracks, which are
  // sunk (the facet fades out towards them so the relief stays continuous); pale rock
  // weathered proud, lichen a thin crust.
  const double tilt_x = 2.0 * Hash01(static_cast<std::int64_t>(cracks.id), 17, seed + 3) - 1.0;
  const double tilt_y = 2.0 * Hash01(static_cast<std::int64_t>(cracks.id), 19, seed + 3) - 1.0;
  const double cell_m = 0.1 * tile_m;
  const double facet_m = kStoneFacetSlope * cell_m * (tilt_x * cracks.dx + tilt_y * cracks.dy);
  const double lip = Dome(crack);
  const double height =
      facet_m * lip - kStoneCrackM * (1.0 - lip) + kStoneWeatherM * base +
      (lichen > 0.62 ? kStoneLichenM * std::min((lichen - 0.62) * 4.0, 1.0) : 0.0);
  return {Scale(c, 0.45 + 0.55 * crack), height, lichen > 0.62 ? 0.95 : 0.8};
}

/// Near-white paint, worn through in spots to the dark surface underneath.
Texel PaintTexel(double x, double y, std::uint64_t seed) {
  const double wear = Fbm(x, y, 16, 4, seed);
  const double grit =
      Hash01(static_cast<std::int64_t>(x * 512), static_cast<std::int64_t>(y * 512), seed + 1);
  // Relief: the paint layer stands on the road, its worn edges rounded; chips go through it.
  const double layer = Rise(0.68 - wear, 0.04);
  if (wear > 0.68 || grit > 0.985) return {{0.22, 0.22, 0.23}, 0.0, 0.9};
  const double sheen = Fbm(x, y, 32, 2, seed + 2);
  const double g = 0.82 + 0.15 * sheen;
  return {{g, g, g * 0.98}, kPaintLayerM * layer + kPaintGrainM * sheen, 0.5};
}

/// The texel of `kind` at (x, y) in [0, 1)^2; `seed` is the kind's own (MakeSurface's kind_seed).
Texel Sample(TextureKind kind, double x, double y, std::uint64_t seed) {
  switch (kind) {
    case TextureKind::kGrass:
      return GrassTexel(x, y, seed);
    case TextureKind::kDirt:
      return DirtTexel(x, y, seed);
    case TextureKind::kGravel:
      return GravelTexel(x, y, seed);
    case TextureKind::kAsphalt:
      return AsphaltTexel(x, y, seed);
    case TextureKind::kConcrete:
      return ConcreteTexel(x, y, seed);
    case TextureKind::kBrick:
      return BrickTexel(x, y, seed);
    case TextureKind::kBark:
      return BarkTexel(x, y, seed);
    case TextureKind::kFoliage:
      return FoliageTexel(x, y, seed);
    case TextureKind::kMetal:
      return MetalTexel(x, y, seed);
    case TextureKind::kFacade:
      return FacadeTexel(x, y, seed);
    case TextureKind::kStone:
      return StoneTexel(x, y, seed);
    case TextureKind::kPaint:
      return PaintTexel(x, y, seed);
  }
  return {{1.0, 0.0, 1.0}, 0.0, 1.0};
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

double NominalTileMetres(TextureKind kind) {
  switch (kind) {
    case TextureKind::kBrick:
      return 1.2;
    case TextureKind::kBark:
    case TextureKind::kMetal:
    case TextureKind::kPaint:
      return 1.0;
    case TextureKind::kGravel:
    case TextureKind::kFoliage:
    case TextureKind::kStone:
      return 2.0;
    case TextureKind::kFacade:
      return 7.0;
    case TextureKind::kGrass:
    case TextureKind::kDirt:
    case TextureKind::kAsphalt:
    case TextureKind::kConcrete:
      return 4.0;
  }
  return 4.0;
}

namespace {

/// Perceptual roughness of a kind's main material (the table in textures.h).
float NominalRoughness(TextureKind kind) {
  switch (kind) {
    case TextureKind::kGrass:
      return 0.7f;
    case TextureKind::kDirt:
      return 0.95f;
    case TextureKind::kGravel:
      return 0.8f;
    case TextureKind::kAsphalt:
      return 0.9f;
    case TextureKind::kConcrete:
      return 0.9f;
    case TextureKind::kBrick:
      return 0.85f;
    case TextureKind::kBark:
      return 0.9f;
    case TextureKind::kFoliage:
      return 0.6f;
    case TextureKind::kMetal:
      return 0.35f;
    case TextureKind::kFacade:
      return 0.85f;
    case TextureKind::kStone:
      return 0.8f;
    case TextureKind::kPaint:
      return 0.5f;
  }
  return 1.0f;
}

}  // namespace

SurfaceMaps MakeSurface(TextureKind kind, int size_px, std::uint64_t seed) {
  VTRB_CHECK(size_px >= 8 && size_px <= 4096);
  SurfaceMaps maps;
  maps.albedo = robot::RgbImage(size_px, size_px);
  const std::size_t texels = static_cast<std::size_t>(size_px) * size_px;
  maps.height.resize(texels);
  maps.roughness_map.resize(texels);
  maps.roughness = NominalRoughness(kind);
  const std::uint64_t kind_seed = Mix64(seed * 131 + static_cast<std::uint64_t>(kind));
  const double tile_m = NominalTileMetres(kind);
  // Sample every texel at its centre: colour quantised to 8 bits, height in tile widths.
  double height_sum = 0.0;
  for (int row = 0; row < size_px; ++row) {
    std::uint8_t* out = maps.albedo.Row(row);
    const double y = (row + 0.5) / size_px;
    for (int col = 0; col < size_px; ++col) {
      const double x = (col + 0.5) / size_px;
      const Texel texel = Sample(kind, x, y, kind_seed);
      for (int k = 0; k < 3; ++k) {
        out[3 * col + k] =
            static_cast<std::uint8_t>(std::lround(std::clamp(texel.colour[k], 0.0, 1.0) * 255.0));
      }
      const std::size_t i = static_cast<std::size_t>(row) * size_px + col;
      const double height = texel.height_m / tile_m;
      maps.height[i] = static_cast<float>(height);
      maps.roughness_map[i] = static_cast<float>(texel.roughness);
      height_sum += height;
    }
  }
  // Remove the tile's mean height.
  const auto mean = static_cast<float>(height_sum / static_cast<double>(texels));
  for (float& h : maps.height) h -= mean;
  return maps;
}

robot::RgbImage MakeTexture(TextureKind kind, int size_px, std::uint64_t seed) {
  return MakeSurface(kind, size_px, seed).albedo;
}

std::vector<float> TangentNormals(const std::vector<float>& height, int size_px) {
  VTRB_CHECK(size_px >= 3);
  VTRB_CHECK(height.size() == static_cast<std::size_t>(size_px) * size_px);
  std::vector<float> normals(3 * height.size());
  const auto at = [&](int row, int col) {
    return static_cast<double>(height[static_cast<std::size_t>(row) * size_px + col]);
  };
  // Periodic central differences, per tile width (texel spacing 1 / size_px), then the unit
  // normal of the surface (u, v, h(u, v)).
  const double half_per_texel = 0.5 * size_px;
  for (int row = 0; row < size_px; ++row) {
    const int up = (row + size_px - 1) % size_px;
    const int down = (row + 1) % size_px;
    for (int col = 0; col < size_px; ++col) {
      const int left = (col + size_px - 1) % size_px;
      const int right = (col + 1) % size_px;
      const double dh_du = (at(row, right) - at(row, left)) * half_per_texel;
      const double dh_dv = (at(down, col) - at(up, col)) * half_per_texel;
      const double norm = std::sqrt(1.0 + dh_du * dh_du + dh_dv * dh_dv);
      float* n = normals.data() + 3 * (static_cast<std::size_t>(row) * size_px + col);
      n[0] = static_cast<float>(-dh_du / norm);
      n[1] = static_cast<float>(-dh_dv / norm);
      n[2] = static_cast<float>(1.0 / norm);
    }
  }
  return normals;
}

}  // namespace vtrb::scenes
