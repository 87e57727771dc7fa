#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scenes/textures.h"

namespace vtrb::scenes {

/// A route to teach: a polyline on the ground, world frame (x east, y north), metres. Distances
/// along it are arc length from the first point.
class Route {
 public:
  /// Throws vtrb::InputError if there are fewer than two points or two consecutive points coincide.
  explicit Route(std::vector<Eigen::Vector2d> points);

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  double Length() const { return cumulative_.back(); }
  /// Point at `distance_m` along the route (clamped to [0, Length()]).
  Eigen::Vector2d PointAt(double distance_m) const;
  /// Heading of the route's tangent at `distance_m`, radians from +x, counter-clockwise.
  double HeadingAt(double distance_m) const;

 private:
  std::size_t SegmentAt(double distance_m) const;

  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;
};

/// One object of a world description. Positions are world frame, metres; `position` z is the height
/// of the object's base above the ground (boxes: their centre).
struct SceneObject {
  enum class Kind { kBox, kPole, kTree, kFence, kSphere };
  Kind kind = Kind::kBox;
  std::string name;
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 3> size{1, 1, 1};  ///< box: full lengths; sphere: radius in [0]
  double yaw_deg = 0.0;
  double height_m = 3.0;           ///< pole, tree, fence
  double radius_m = 0.1;           ///< pole and tree trunk
  double crown_radius_m = 2.0;     ///< tree
  std::array<double, 2> to{0, 0};  ///< fence: end point (position is the start)
  TextureKind texture = TextureKind::kConcrete;
};

/// A world description, as read from YAML (see scenes/worlds/*.yaml for the format).
struct WorldDescription {
  std::string name;
  std::uint64_t seed = 1;
  double extent_m = 60.0;  ///< scale of the world for the renderer (clip planes, fog, shadow box)
  std::array<double, 2> ground_size_m{200, 200};
  TextureKind ground_texture = TextureKind::kGrass;
  double ground_tile_m = 4.0;  ///< one texture tile spans this many metres
  int texture_size_px = 512;
  std::vector<Eigen::Vector2d> route;
  std::vector<SceneObject> objects;
};

/// Reads a world description. Throws vtrb::InputError with file:line:col and the field on bad
/// input.
WorldDescription LoadWorldDescription(const std::filesystem::path& file);

/// Directory of the shipped world descriptions (scenes/worlds), overridable with $VTRB_WORLDS_DIR.
std::filesystem::path ShippedWorldsDir();

/// A world given by name (a shipped world) or by a path to a YAML description. Throws
/// vtrb::InputError naming the world when there is no such name or file.
std::filesystem::path ResolveWorldFile(const std::string& name_or_file);

/// A world ready for the simulator: MJCF fragments that reference generated texture files, and the
/// route.
struct GeneratedWorld {
  std::string name;
  std::filesystem::path directory;  ///< holds the generated textures; MJCF paths are relative to it
  std::string assets_xml;           ///< inside <asset>
  std::string worldbody_xml;        ///< inside <worldbody>
  double extent_m = 60.0;
  Route route;
};

/// Generates the world's textures into `directory` (created if needed; files are written
/// atomically) and its MJCF fragments. Deterministic: the same description gives byte-identical
/// files.
GeneratedWorld GenerateWorld(const WorldDescription& description,
                             const std::filesystem::path& directory);

}  // namespace vtrb::scenes
