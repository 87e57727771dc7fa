// Generating a world: textures, heightfield, MJCF fragments and obstacle footprints.
#include "scenes/world.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "robot/util/atomic_file.h"
#include "robot/util/check.h"
#include "robot/util/hash.h"
#include "robot/util/mjcf_text.h"

namespace vtrb::scenes {
namespace {

using Kind = SceneObject::Kind;
constexpr double kDegToRad = std::numbers::pi / 180.0;

/// A small deterministic generator (splitmix64) with a uniform draw that is the same on every
/// platform (unlike the standard library's distributions).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : state_(seed) {}
  double Uniform(double lo, double hi) {
    state_ += 0x9e3779b97f4a7c15ULL;
    return lo + (hi - lo) * static_cast<double>(Mix64(state_) >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t state_;
};

/// Drops interior points where the polyline goes on straight (within 0.05 degrees).
std::vector<Eigen::Vector2d> DropStraightPoints(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2d> out = {points.front()};
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d a = (points[i] - out.back()).normalized();
    const Eigen::Vector2d b = (points[i + 1] - points[i]).normalized();
    if (a.x() * b.y() - a.y() * b.x() > std::sin(0.05 * kDegToRad) ||
        a.x() * b.y() - a.y() * b.x() < -std::sin(0.05 * kDegToRad) || a.dot(b) < 0) {
      out.push_back(points[i]);
    }
  }
  out.push_back(points.back());
  return out;
}

/// Writes the MJCF of a world's geometry and collects the obstacles' footprints.
/// MJCF attributes of a cylinder of `radius` from (x0, y0, z0) to (x1, y1, z1).
std::string CylinderGeom(double radius, double x0, double y0, double z0, double x1, double y1,
                         double z1) {
  return "type=\"cylinder\" size=\"" + MjcfNumber(radius) + "\" fromto=\"" +
         MjcfVector(x0, y0, z0) + " " + MjcfVector(x1, y1, z1) + "\"";
}

/// MJCF attributes of a box of half sizes `half` at `pos`, turned by `yaw_rad` about z.
std::string BoxGeom(const Eigen::Vector3d& half, const Eigen::Vector3d& pos, double yaw_rad) {
  return "type=\"box\" size=\"" + MjcfVector(half.x(), half.y(), half.z()) + "\" pos=\"" +
         MjcfVector(pos.x(), pos.y(), pos.z()) + "\" euler=\"0 0 " +
         MjcfNumber(yaw_rad / kDegToRad) + "\"";
}

class Emitter {
 public:
  Emitter(const WorldDescription& description, const std::optional<TerrainGrid>& terrain)
      : description_(description), terrain_(terrain) {}

  double Ground(double x, double y) const { return terrain_ ? terrain_->HeightAt(x, y) : 0.0; }

  /// The name of a material with `texture`, tinted by `rgb` (white = none); declared once.
  std::string Material(TextureKind texture, std::array<double, 3> rgb = {1, 1, 1},
                       double specular = 0.05) {
    std::ostringstream name;
    name << "mat_" << TextureName(texture);
    if (rgb != std::array<double, 3>{1, 1, 1}) {
      for (double c : rgb) name << "_" << std::lround(c * 100);
    }
    if (!materials_.contains(name.str())) {
      textures_.insert(texture);
      const double tile = texture == description_.ground_texture ? description_.ground_tile_m
                                                                 : NominalTileMetres(texture);
      std::ostringstream xml;
      xml << "    <material name=\"" << name.str() << "\" texture=\"tex_" << TextureName(texture)
          << "\" texrepeat=\"" << MjcfNumber(1.0 / tile) << " " << MjcfNumber(1.0 / tile)
          << "\" texuniform=\"true\" rgba=\"" << MjcfVector(rgb[0], rgb[1], rgb[2])
          << " 1\" specular=\"" << MjcfNumber(specular) << "\" shininess=\"0.1\"/>\n";
      materials_[name.str()] = xml.str();
    }
    return name.str();
  }

  /// One geom line; `attributes` holds everything but the name and material.
  void Geom(const std::string& name, const std::string& attributes, const std::string& material,
            bool collides) {
    body_ << "    <geom name=\"" << name << "\" " << attributes << " material=\"" << material
          << "\"" << (collides ? "" : " contype=\"0\" conaffinity=\"0\" group=\"2\"") << "/>\n";
  }

  void Circle(const std::string& name, double x, double y, double radius) {
    Footprint f;
    f.name = name;
    f.centre = {x, y};
    f.radius_m = radius;
    obstacles_.push_back(f);
  }
  void Rectangle(const std::string& name, const Eigen::Vector2d& centre,
                 const Eigen::Vector2d& half_size, double yaw_rad) {
    Footprint f;
    f.name = name;
    f.centre = centre;
    f.half_size_m = half_size;
    f.yaw_rad = yaw_rad;
    obstacles_.push_back(f);
  }

  /// Spacing of the render grid of the visual strips (metres): fine enough for the headlights'
  /// pools of light.
  static constexpr double kStripLightingGridM = 0.5;

  /// Thin boxes laid on the ground along `points` (an open polyline), between arc lengths in
  /// `intervals`, `lateral_m` to the left of it: a track, a road, a line or a curb. Segments follow
  /// the terrain; on flat ground straight runs are pieces of up to 40 m. Strips that collide
  /// (curbs) are boxes, the others planes (visual only).
  void Strip(const std::string& name, const std::vector<Eigen::Vector2d>& points,
             const std::vector<std::array<double, 2>>& intervals, double lateral_m,
             double half_width_m, double height_m, double lift_m, const std::string& material,
             bool collides) {
    const Route line(points);
    // MuJoCo renders at most 200 grid lines a side of a plane: 40 m keeps the lighting grid.
    const double max_piece = terrain_ ? 2.0 : 40.0;
    int piece = 0;
    for (const auto& [s0_raw, s1_raw] : intervals) {
      const double s0 = std::max(0.0, s0_raw);
      const double s1 = std::min(line.Length(), s1_raw);
      if (s1 - s0 < 0.05) continue;

      // The interval's own polyline.
      std::vector<Eigen::Vector2d> part = line.Section(s0, s1);
      if (!terrain_) part = DropStraightPoints(part);

      // Boxes between consecutive points, split to follow the terrain; each is lengthened by
      // the gap its corner would open on the outside.
      for (std::size_t i = 0; i + 1 < part.size(); ++i) {
        const Eigen::Vector2d a0 = part[i];
        const Eigen::Vector2d b0 = part[i + 1];
        const int splits = std::max(1, static_cast<int>(std::ceil((b0 - a0).norm() / max_piece)));
        double overlap = 0.0;
        if (i + 2 < part.size()) {
          const Eigen::Vector2d u = (b0 - a0).normalized();
          const Eigen::Vector2d v = (part[i + 2] - b0).normalized();
          const double turn = std::acos(std::clamp(u.dot(v), -1.0, 1.0));
          overlap = std::min(half_width_m + std::abs(lateral_m), 3.0) * std::tan(0.5 * turn);
        }
        for (int k = 0; k < splits; ++k) {
          const Eigen::Vector2d a = a0 + (b0 - a0) * (double(k) / splits);
          const Eigen::Vector2d b = a0 + (b0 - a0) * (double(k + 1) / splits);
          const Eigen::Vector2d along = (b - a).normalized();
          const Eigen::Vector2d left(-along.y(), along.x());
          const Eigen::Vector2d mid = 0.5 * (a + b) + lateral_m * left;
          const double extra = (k + 1 == splits) ? overlap : 0.0;
          // On terrain, pieces overlap a little so that no seam opens between their tilts.
          const double half_length = 0.5 * (b - a).norm() + 0.5 * extra + (terrain_ ? 0.04 : 0.0);
          const Eigen::Vector2d centre = mid + 0.5 * extra * along;
          // Tilt with the ground: axes along and across the slope.
          const double dz_along = Ground(b.x(), b.y()) - Ground(a.x(), a.y());
          const Eigen::Vector3d x_axis(b.x() - a.x(), b.y() - a.y(), dz_along);
          const double dz_left = Ground(mid.x() + left.x(), mid.y() + left.y()) -
                                 Ground(mid.x() - left.x(), mid.y() - left.y());
          const Eigen::Vector3d y_axis(2 * left.x(), 2 * left.y(), dz_left);
          const double top = Ground(centre.x(), centre.y()) + lift_m + height_m;
          std::ostringstream attributes;
          if (collides) {
            attributes << "type=\"box\" size=\""
                       << MjcfVector(half_length, half_width_m, 0.5 * height_m) << "\" pos=\""
                       << MjcfVector(centre.x(), centre.y(), top - 0.5 * height_m);
          } else {
            // Only the top shows: a plane, which MuJoCo renders as a grid of quads. Lighting is
            // per vertex, so a box (one quad a face) would take the headlights' light at its
            // corners only and stay dark where the beams fall between them.
            attributes << "type=\"plane\" size=\""
                       << MjcfVector(half_length, half_width_m, kStripLightingGridM) << "\" pos=\""
                       << MjcfVector(centre.x(), centre.y(), top);
          }
          attributes << "\" xyaxes=\"" << MjcfVector(x_axis.x(), x_axis.y(), x_axis.z()) << " "
                     << MjcfVector(y_axis.x(), y_axis.y(), y_axis.z()) << "\"";
          const std::string piece_name = name + "_" + std::to_string(piece++);
          Geom(piece_name, attributes.str(), material, collides);
          if (collides) {
            Rectangle(piece_name, centre, {half_length, half_width_m},
                      std::atan2(along.y(), along.x()));
          }
        }
      }
    }
  }

  void Object(const SceneObject& object, std::size_t index);

  std::string AssetsXml(const std::filesystem::path& directory) const;
  std::string BodyXml() const { return body_.str(); }
  std::vector<Footprint> TakeObstacles() { return std::move(obstacles_); }
  /// Where the street lamps' light is, world frame, metres.
  const std::vector<Eigen::Vector3d>& street_lamps() const { return street_lamps_; }

 private:
  /// An object with what its emitter needs: its geoms' name, index, base point, ground height
  /// there, yaw and the unit vector along it.
  struct Placement {
    const SceneObject& object;
    std::string name;
    std::size_t index;
    double x, y, ground, yaw;
    Eigen::Vector2d forward;
  };
  void Box(const Placement& at);
  void Building(const Placement& at);
  void Sphere(const Placement& at);
  void Pole(const Placement& at);
  void Lamp(const Placement& at);
  void Tree(const Placement& at);
  void Bush(const Placement& at);
  void Rock(const Placement& at);
  void Car(const Placement& at);
  void Fence(const Placement& at);
  void TallGrass(const Placement& at);
  void Road(const Placement& at);
  void Marking(const Placement& at);

  /// A uniform draw in [0, 1) fixed by the world's seed, an object and a purpose.
  double Hash01(std::size_t index, int purpose) const {
    return static_cast<double>(
               Mix64(description_.seed * 0x2545F4914F6CDD1DULL + index * 7919 + purpose) >> 11) *
           (1.0 / 9007199254740992.0);
  }

  const WorldDescription& description_;
  const std::optional<TerrainGrid>& terrain_;
  std::ostringstream body_;
  std::map<std::string, std::string> materials_;
  std::set<TextureKind> textures_;
  std::vector<Eigen::Vector3d> street_lamps_;
  std::vector<Footprint> obstacles_;
  int roads_ = 0;  ///< road objects emitted so far (each a layer above the last)
};

void Emitter::Object(const SceneObject& object, std::size_t index) {
  const double x = object.position[0];
  const double y = object.position[1];
  const double yaw = object.yaw_deg * kDegToRad;
  const Placement at{.object = object,
                     .name = "obj_" + (object.name.empty() ? std::to_string(index) : object.name),
                     .index = index,
                     .x = x,
                     .y = y,
                     .ground = Ground(x, y),
                     .yaw = yaw,
                     .forward = {std::cos(yaw), std::sin(yaw)}};
  switch (object.kind) {
    case Kind::kBox:
      return Box(at);
    case Kind::kBuilding:
      return Building(at);
    case Kind::kSphere:
      return Sphere(at);
    case Kind::kPole:
      return Pole(at);
    case Kind::kLamp:
      return Lamp(at);
    case Kind::kTree:
      return Tree(at);
    case Kind::kBush:
      return Bush(at);
    case Kind::kRock:
      return Rock(at);
    case Kind::kCar:
      return Car(at);
    case Kind::kFence:
      return Fence(at);
    case Kind::kTallGrass:
      return TallGrass(at);
    case Kind::kRoad:
      return Road(at);
    case Kind::kMarking:
      return Marking(at);
  }
}

void Emitter::Box(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  const Eigen::Vector3d half(0.5 * object.size[0], 0.5 * object.size[1], 0.5 * object.size[2]);
  Geom(name, BoxGeom(half, {x, y, ground + object.position[2]}, yaw), Material(object.texture),
       true);
  if (object.position[2] - half.z() < 2.0) Rectangle(name, {x, y}, half.head<2>(), yaw);
}

void Emitter::Building(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Walls sunk a little into the ground (for slopes), and a darker roof slab.
  const Eigen::Vector3d half(0.5 * object.size[0], 0.5 * object.size[1],
                             0.5 * object.size[2] + 0.25);
  Geom(name, BoxGeom(half, {x, y, ground + half.z() - 0.5}, yaw), Material(object.texture), true);
  Geom(name + "_roof",
       BoxGeom({half.x() + 0.15, half.y() + 0.15, 0.12},
               {x, y, ground + object.size[2] - 0.25 + 0.12}, yaw),
       Material(TextureKind::kConcrete, {0.45, 0.43, 0.42}), false);
  Rectangle(name, {x, y}, {half.x() + 0.15, half.y() + 0.15}, yaw);
}

void Emitter::Sphere(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  Geom(name,
       "type=\"sphere\" size=\"" + MjcfNumber(object.radius_m) + "\" pos=\"" +
           MjcfVector(x, y, ground + object.position[2]) + "\"",
       Material(object.texture), true);
  if (object.position[2] - object.radius_m < 2.0) Circle(name, x, y, object.radius_m);
}

void Emitter::Pole(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  Geom(name, CylinderGeom(object.radius_m, x, y, ground - 0.2, x, y, ground + object.height_m),
       Material(object.texture), true);
  Circle(name, x, y, object.radius_m);
}

void Emitter::Lamp(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Post, an arm reaching out along yaw_deg, and the lamp head at its end.
  const double top = ground + object.height_m;
  const Eigen::Vector2d tip = Eigen::Vector2d(x, y) + 1.4 * forward;
  const std::string metal = Material(TextureKind::kMetal, {0.55, 0.57, 0.6});
  Geom(name, CylinderGeom(object.radius_m, x, y, ground - 0.2, x, y, top), metal, true);
  Geom(name + "_arm",
       "type=\"capsule\" size=\"0.045\" fromto=\"" + MjcfVector(x, y, top - 0.05) + " " +
           MjcfVector(tip.x(), tip.y(), top + 0.1) + "\"",
       metal, false);
  Geom(name + "_head", BoxGeom({0.35, 0.16, 0.08}, {tip.x(), tip.y(), top + 0.02}, yaw),
       Material(TextureKind::kMetal, {0.3, 0.3, 0.32}), false);
  // The lamp's light sits just under its head.
  street_lamps_.emplace_back(tip.x(), tip.y(), top - 0.07);
  Circle(name, x, y, object.radius_m);
}

void Emitter::Tree(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Trunk up into the crown, then overlapping foliage ellipsoids placed by the seed.
  const double crown_base = 0.45 * object.height_m;
  Geom(name + "_trunk",
       CylinderGeom(object.radius_m, x, y, ground - 0.2, x, y,
                    ground + crown_base + 0.3 * (object.height_m - crown_base)),
       Material(TextureKind::kBark), true);
  Circle(name + "_trunk", x, y, object.radius_m);
  const double r = object.crown_radius_m;
  const double crown_mid = 0.5 * (crown_base + object.height_m);
  const double half_height = 0.5 * (object.height_m - crown_base);
  double lowest = 1e9;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * std::numbers::pi * Hash01(index, 10 + k);
    const double d = (k == 0 ? 0.0 : 0.45 * r);
    const double dz = (k == 0 ? 0.0 : (Hash01(index, 20 + k) - 0.5) * half_height);
    const double s = (k == 0 ? 1.0 : 0.7);
    lowest = std::min(lowest, crown_mid + dz - s * half_height);
    Geom(name + "_crown" + std::to_string(k),
         "type=\"ellipsoid\" size=\"" + MjcfVector(s * r, s * r, s * half_height) + "\" pos=\"" +
             MjcfVector(x + d * std::cos(a), y + d * std::sin(a), ground + crown_mid + dz) + "\"",
         Material(TextureKind::kFoliage), false);
  }
  // A crown low enough to sweep the camera counts as an obstacle.
  if (lowest < 2.2) Circle(name + "_crown", x, y, 0.45 * r + 0.7 * r);
}

void Emitter::Bush(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  const double r = object.radius_m;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * std::numbers::pi * Hash01(index, 30 + k);
    const double d = (k == 0 ? 0.0 : 0.35 * r);
    const double s = (k == 0 ? 1.0 : 0.75);
    Geom(name + "_" + std::to_string(k),
         "type=\"ellipsoid\" size=\"" +
             MjcfVector(s * r * 0.8, s * r * 0.8, s * 0.5 * object.height_m) + "\" pos=\"" +
             MjcfVector(x + d * std::cos(a), y + d * std::sin(a), ground + 0.45 * object.height_m) +
             "\"",
         Material(TextureKind::kFoliage, {0.85, 0.95, 0.8}), k == 0);
  }
  Circle(name, x, y, r);
}

void Emitter::Rock(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  const double r = object.radius_m;
  const double squash = 0.5 + 0.3 * Hash01(index, 40);
  Geom(name,
       "type=\"ellipsoid\" size=\"" +
           MjcfVector(r, r * (0.7 + 0.3 * Hash01(index, 41)), r * squash) + "\" pos=\"" +
           MjcfVector(x, y, ground + 0.3 * r * squash) + "\" euler=\"0 0 " +
           MjcfNumber(360.0 * Hash01(index, 42)) + "\"",
       Material(object.texture), true);
  Circle(name, x, y, r);
}

void Emitter::Car(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Body, cabin with dark windows, four wheels.
  const std::string paint = Material(TextureKind::kMetal, object.colour, 0.5);
  Geom(name, BoxGeom({2.2, 0.9, 0.36}, {x, y, ground + 0.62}, yaw), paint, true);
  const Eigen::Vector2d cabin = Eigen::Vector2d(x, y) - 0.25 * forward;
  Geom(name + "_cabin", BoxGeom({1.15, 0.8, 0.3}, {cabin.x(), cabin.y(), ground + 1.27}, yaw),
       Material(TextureKind::kFacade, {0.35, 0.38, 0.45}, 0.6), false);
  const Eigen::Vector2d side(-forward.y(), forward.x());
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d c =
        Eigen::Vector2d(x, y) + (k < 2 ? 1.35 : -1.35) * forward + (k % 2 == 0 ? 0.8 : -0.8) * side;
    const Eigen::Vector2d a = c - 0.11 * side;
    const Eigen::Vector2d b = c + 0.11 * side;
    Geom(name + "_wheel" + std::to_string(k),
         CylinderGeom(0.32, a.x(), a.y(), ground + 0.32, b.x(), b.y(), ground + 0.32),
         Material(TextureKind::kMetal, {0.12, 0.12, 0.12}), false);
  }
  Rectangle(name, {x, y}, {2.25, 0.95}, yaw);
}

void Emitter::Fence(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Posts every 2.5 m, a top rail, a mid rail and a bottom wire.
  const Eigen::Vector2d a(x, y);
  const Eigen::Vector2d b(object.to[0], object.to[1]);
  const double length = (b - a).norm();
  const int posts = static_cast<int>(std::ceil(length / 2.5)) + 1;
  const std::string metal = Material(TextureKind::kMetal);
  for (int k = 0; k < posts; ++k) {
    const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / (posts - 1));
    const double g = Ground(q.x(), q.y());
    Geom(name + "_post" + std::to_string(k),
         CylinderGeom(0.035, q.x(), q.y(), g - 0.2, q.x(), q.y(), g + object.height_m), metal,
         true);
  }
  for (double h : {object.height_m - 0.02, 0.5 * object.height_m, 0.1}) {
    Geom(name + "_rail" + MjcfNumber(h),
         "type=\"capsule\" size=\"0.02\" fromto=\"" +
             MjcfVector(a.x(), a.y(), Ground(a.x(), a.y()) + h) + " " +
             MjcfVector(b.x(), b.y(), Ground(b.x(), b.y()) + h) + "\"",
         metal, false);
  }
  Rectangle(name, 0.5 * (a + b), {0.5 * length, 0.05}, std::atan2(b.y() - a.y(), b.x() - a.x()));
}

void Emitter::TallGrass(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Clumps of upright blades in random directions, visual only (drivable). Each clump is one
  // thin panel: a few per patch keep the world's geom count (render and physics cost) low.
  const double area = std::numbers::pi * object.radius_m * object.radius_m;
  const int clumps =
      std::clamp(static_cast<int>(std::lround(area * object.density_per_m2 / 10.0)), 1, 40);
  const std::string grass = Material(TextureKind::kGrass, {1.0, 0.95, 0.6});
  for (int k = 0; k < clumps; ++k) {
    const double angle = 2.0 * std::numbers::pi * Hash01(index, 1000 + 3 * k);
    const double dist = object.radius_m * std::sqrt(Hash01(index, 1001 + 3 * k));
    const double h = object.height_m * (0.7 + 0.5 * Hash01(index, 1002 + 3 * k));
    const double px = x + dist * std::cos(angle);
    const double py = y + dist * std::sin(angle);
    Geom(name + "_" + std::to_string(k),
         BoxGeom({0.45, 0.015, 0.5 * h}, {px, py, Ground(px, py) + 0.5 * h - 0.05}, 7.0 * angle),
         grass, false);
  }
}

void Emitter::Road(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  // Paving, then lines on it, then curbs beside it (with gaps for driveways).
  const std::vector<Eigen::Vector2d> points =
      SmoothRoute(object.points, object.closed,
                  object.corner_radius_m < 0 ? 1.5 * object.width_m : object.corner_radius_m, 1.0);
  const double length = Route(points).Length();
  const double half = 0.5 * object.width_m;
  // Each road a little above the one before, so that where roads meet (a track joining a
  // street) one covers the other instead of the two flickering through each other; at most
  // 8 mm, below the lines' 10 mm (later roads share the top layer).
  const double layer = 0.002 * std::min(roads_++, 4);
  Strip(name, points, {{0, length}}, 0.0, half, 0.02, layer, Material(object.texture), false);
  const std::string white = Material(TextureKind::kPaint, {0.95, 0.95, 0.92});
  const std::string yellow = Material(TextureKind::kPaint, {0.95, 0.78, 0.2});
  if (object.centre_line) {
    std::vector<std::array<double, 2>> dashes = {{0, length}};
    if (object.dashed) {
      dashes.clear();
      for (double s = 0; s < length; s += 9.0) dashes.push_back({s, s + 3.0});
    }
    Strip(name + "_centre", points, dashes, 0.0, 0.06, 0.01, 0.02 + layer, yellow, false);
  }
  if (object.edge_lines) {
    for (double side : {-1.0, 1.0}) {
      Strip(name + (side < 0 ? "_edge_r" : "_edge_l"), points, {{0, length}}, side * (half - 0.35),
            0.07, 0.01, 0.02 + layer, white, false);
    }
  }
  if (object.curbs) {
    std::vector<std::array<double, 2>> kept;
    double from = 0.0;
    std::vector<std::array<double, 2>> gaps = object.curb_gaps_m;
    std::sort(gaps.begin(), gaps.end());
    for (const auto& gap : gaps) {
      if (gap[0] > from) kept.push_back({from, gap[0]});
      from = std::max(from, gap[1]);
    }
    if (from < length) kept.push_back({from, length});
    const std::string concrete = Material(TextureKind::kConcrete, {0.85, 0.85, 0.85});
    for (double side : {-1.0, 1.0}) {
      Strip(name + (side < 0 ? "_curb_r" : "_curb_l"), points, kept, side * (half + 0.1), 0.1, 0.15,
            -0.01, concrete, true);
    }
  }
}

void Emitter::Marking(const Placement& at) {
  const auto& [object, name, index, x, y, ground, yaw, forward] = at;
  const Route line(object.points);
  std::vector<std::array<double, 2>> dashes = {{0, line.Length()}};
  if (object.dashed) {
    dashes.clear();
    for (double s = 0; s < line.Length(); s += 1.2) dashes.push_back({s, s + 0.6});
  }
  Strip(name, object.points, dashes, 0.0, 0.5 * object.width_m, 0.01, 0.025,
        Material(TextureKind::kPaint, object.colour), false);
}

std::string Emitter::AssetsXml(const std::filesystem::path& directory) const {
  // Each texture as PNG (deterministic encoder settings), then the materials that use them.
  std::filesystem::create_directories(directory / "textures");
  std::ostringstream assets;
  for (TextureKind kind : textures_) {
    const robot::RgbImage image =
        MakeTexture(kind, description_.texture_size_px, description_.seed);
    cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.pixels.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> png;
    VTRB_CHECK(cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 6}));
    const std::string file = "textures/" + std::string(TextureName(kind)) + ".png";
    WriteFileAtomically(directory / file,
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    assets << "    <texture name=\"tex_" << TextureName(kind) << "\" type=\"2d\" file=\"" << file
           << "\"/>\n";
  }
  for (const auto& [name, xml] : materials_) assets << xml;
  return assets.str();
}

}  // namespace

double Footprint::DistanceTo(const Eigen::Vector2d& point) const {
  if (radius_m > 0.0) return (point - centre).norm() - radius_m;
  // The point in the rectangle's frame, folded into its first quadrant.
  const Eigen::Vector2d d = point - centre;
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  const Eigen::Vector2d q(std::abs(c * d.x() + s * d.y()) - half_size_m.x(),
                          std::abs(-s * d.x() + c * d.y()) - half_size_m.y());
  return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
}

double GeneratedWorld::GroundHeight(double x, double y) const {
  return terrain ? terrain->HeightAt(x, y) : 0.0;
}

std::vector<SceneObject> ExpandObjects(const WorldDescription& description) {
  std::vector<SceneObject> objects = description.objects;
  const std::vector<Eigen::Vector2d> route = SmoothRoute(
      description.route.points, description.route.closed, description.route.corner_radius_m, 0.5);
  std::vector<Eigen::Vector2d> placed;
  for (std::size_t g = 0; g < description.generators.size(); ++g) {
    const ObjectGenerator& generator = description.generators[g];
    Draw draw(Mix64(description.seed * 1000003ULL + g));

    // One object from the prototype at (x, y), with the generator's random size and yaw.
    auto make = [&](const Eigen::Vector2d& xy, double yaw_deg) {
      SceneObject object = generator.prototype;
      const double scale = draw.Uniform(generator.scale[0], generator.scale[1]);
      object.position[0] = xy.x();
      object.position[1] = xy.y();
      object.height_m *= scale;
      object.radius_m *= scale;
      object.crown_radius_m *= scale;
      for (double& s : object.size) s *= scale;
      for (Eigen::Vector2d& p : object.points) p += xy;
      object.yaw_deg = yaw_deg + draw.Uniform(-1, 1) * generator.yaw_jitter_deg;
      if (!object.name.empty()) object.name += "_" + std::to_string(objects.size());
      objects.push_back(object);
      placed.push_back(xy);
    };

    if (generator.layout == ObjectGenerator::Layout::kScatter) {
      // Rejection sampling: away from the route and from everything placed so far.
      const auto& r = generator.region;
      int made = 0;
      for (int attempt = 0; attempt < 50 * generator.count && made < generator.count; ++attempt) {
        const Eigen::Vector2d xy(draw.Uniform(r[0], r[2]), draw.Uniform(r[1], r[3]));
        if (DistanceToPolyline(route, xy) < generator.route_clearance_m) continue;
        if (std::ranges::any_of(placed, [&](const Eigen::Vector2d& p) {
              return (p - xy).norm() < generator.min_spacing_m;
            })) {
          continue;
        }
        make(xy, generator.prototype.yaw_deg + draw.Uniform(0, 360));
        ++made;
      }
    } else {
      // A row of places, some left empty, each jittered.
      const Eigen::Vector2d from(generator.from[0], generator.from[1]);
      const Eigen::Vector2d to(generator.to[0], generator.to[1]);
      const int places = static_cast<int>(std::floor((to - from).norm() / generator.spacing_m)) + 1;
      const double row_yaw = std::atan2(to.y() - from.y(), to.x() - from.x()) / kDegToRad;
      for (int k = 0; k < places; ++k) {
        const Eigen::Vector2d at =
            places == 1 ? from : from + (to - from).normalized() * (k * generator.spacing_m);
        const double keep = draw.Uniform(0, 1);
        const Eigen::Vector2d jitter(draw.Uniform(-1, 1), draw.Uniform(-1, 1));
        if (keep >= generator.fill) continue;
        make(at + generator.jitter_m * jitter, row_yaw + generator.prototype.yaw_deg);
      }
    }
  }
  return objects;
}

GeneratedWorld GenerateWorld(const WorldDescription& description,
                             const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);

  // The route, and the area around it that the camera sees up close: the fine ground and the
  // terrain cover it (each costs render time in proportion to its area).
  const RouteDescription& r = description.route;
  const Route route(SmoothRoute(r.points, r.closed, r.corner_radius_m, 0.5));
  Eigen::Vector2d lo = route.points().front();
  Eigen::Vector2d hi = lo;
  for (const auto& p : route.points()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d half_ground(0.5 * description.ground_size_m[0],
                                    0.5 * description.ground_size_m[1]);
  lo = (lo - Eigen::Vector2d(25, 25)).cwiseMax(-half_ground);
  hi = (hi + Eigen::Vector2d(25, 25)).cwiseMin(half_ground);

  // Terrain, when the ground is not flat: over the route's area and a little more, fading to the
  // flat ground beyond.
  std::optional<TerrainGrid> terrain;
  if (!description.terrain.flat()) {
    const Eigen::Vector2d t_lo = (lo - Eigen::Vector2d(15, 15)).cwiseMax(-half_ground);
    const Eigen::Vector2d t_hi = (hi + Eigen::Vector2d(15, 15)).cwiseMin(half_ground);
    terrain.emplace(description.terrain, t_hi - t_lo, description.seed, 0.5 * (t_lo + t_hi));
    terrain->WriteMujocoHeightfield(directory / "terrain.bin");
  }
  Emitter emit(description, terrain);

  // Ground. Planes render as a grid of quads (their third size is its spacing), and per-vertex
  // lighting (headlights) needs a fine grid, which costs render time: so a finely gridded plane
  // (or the heightfield) covers the route and its surroundings, and a coarse plane, a little
  // lower, the rest.
  std::ostringstream ground;
  const std::string ground_material = emit.Material(description.ground_texture);
  const std::string friction = "condim=\"3\" friction=\"0.5 0.005 0.0001\"";
  if (terrain) {
    ground << "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain\" pos=\""
           << MjcfVector(terrain->centre_m().x(), terrain->centre_m().y(), terrain->min_height())
           << "\" material=\"" << ground_material << "\" " << friction << "/>\n";
  } else {
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    ground << "    <geom name=\"ground\" type=\"plane\" size=\""
           << MjcfVector(0.5 * (hi - lo).x(), 0.5 * (hi - lo).y(), 1.0) << "\" pos=\""
           << MjcfVector(centre.x(), centre.y(), 0.0) << "\" material=\"" << ground_material
           << "\" " << friction << "/>\n";
  }
  // The coarse ground: four planes around the near ground's rectangle (a ring, so that nothing
  // overlaps the fine plane or hides the heightfield's hollows).
  const Eigen::Vector2d inner_lo = terrain ? terrain->centre_m() - 0.5 * terrain->size_m() : lo;
  const Eigen::Vector2d inner_hi = terrain ? terrain->centre_m() + 0.5 * terrain->size_m() : hi;
  const Eigen::Vector2d outer = 1.5 * half_ground;
  const std::array<std::array<double, 4>, 4> ring = {
      {{-outer.x(), inner_hi.y(), outer.x(), outer.y()},         // north
       {-outer.x(), -outer.y(), outer.x(), inner_lo.y()},        // south
       {-outer.x(), inner_lo.y(), inner_lo.x(), inner_hi.y()},   // west
       {inner_hi.x(), inner_lo.y(), outer.x(), inner_hi.y()}}};  // east
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const auto& [x0, y0, x1, y1] = ring[k];
    if (x1 - x0 < 0.01 || y1 - y0 < 0.01) continue;
    ground << "    <geom name=\"ground_far" << k << "\" type=\"plane\" size=\""
           << MjcfVector(0.5 * (x1 - x0), 0.5 * (y1 - y0), 10.0) << "\" pos=\""
           << MjcfVector(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0) << "\" material=\""
           << ground_material << "\" contype=\"0\" conaffinity=\"0\" group=\"2\"/>\n";
  }
  std::string hfield_asset;
  if (terrain) {
    hfield_asset = "    <hfield name=\"terrain\" file=\"terrain.bin\" size=\"" +
                   MjcfVector(0.5 * terrain->size_m().x(), 0.5 * terrain->size_m().y(),
                              std::max(terrain->max_height() - terrain->min_height(), 1e-3)) +
                   " 0.5\"/>\n";
  }

  // The route as a track laid on the ground.
  if (r.surface) {
    emit.Strip("track", route.points(), {{0, route.Length()}}, 0.0, 0.5 * r.width_m, 0.016, -0.008,
               emit.Material(*r.surface), false);
  }

  // Objects, the described ones and the generated ones.
  const std::vector<SceneObject> objects = ExpandObjects(description);
  for (std::size_t i = 0; i < objects.size(); ++i) emit.Object(objects[i], i);

  return GeneratedWorld{.name = description.name,
                        .directory = directory,
                        .assets_xml = hfield_asset + emit.AssetsXml(directory),
                        .worldbody_xml = ground.str() + emit.BodyXml(),
                        .extent_m = description.extent_m,
                        .route = route,
                        .route_closed = r.closed,
                        .terrain = std::move(terrain),
                        .obstacles = emit.TakeObstacles(),
                        .object_count = objects.size(),
                        .street_lamps = emit.street_lamps(),
                        .texture_seed = description.seed};
}

}  // namespace vtrb::scenes
