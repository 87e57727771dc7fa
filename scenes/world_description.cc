// Reading world descriptions from YAML, and finding the shipped worlds.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "config/yaml_reader.h"
#include "robot/util/input_error.h"
#include "robot/util/mjcf_text.h"
#include "scenes/world.h"

#ifndef VTRB_SHIPPED_WORLDS_DIR
#error "VTRB_SHIPPED_WORLDS_DIR must name the scenes/worlds directory"
#endif

namespace vtrb::scenes {
namespace {

using Kind = SceneObject::Kind;

/// Every object kind with its YAML name: the one place that pairs them.
const std::vector<std::pair<Kind, std::string>>& KindNames() {
  static const std::vector<std::pair<Kind, std::string>> names = {{Kind::kBox, "box"},
                                                                  {Kind::kBuilding, "building"},
                                                                  {Kind::kPole, "pole"},
                                                                  {Kind::kLamp, "lamp"},
                                                                  {Kind::kTree, "tree"},
                                                                  {Kind::kBush, "bush"},
                                                                  {Kind::kRock, "rock"},
                                                                  {Kind::kCar, "car"},
                                                                  {Kind::kFence, "fence"},
                                                                  {Kind::kSphere, "sphere"},
                                                                  {Kind::kTallGrass, "tall_grass"},
                                                                  {Kind::kRoad, "road"},
                                                                  {Kind::kMarking, "marking"}};
  return names;
}

/// Reads a texture name; an error lists the allowed names.
TextureKind ReadTexture(yaml::MapReader& map, const std::string& key, TextureKind fallback) {
  std::string name;
  if (!map.Optional(key, name)) return fallback;
  const auto kind = TextureFromName(name);
  std::string allowed = "one of";
  for (TextureKind k : AllTextureKinds()) allowed += " " + std::string(TextureName(k));
  map.Check(kind.has_value(), key, allowed);
  return *kind;
}

void ReadRange(yaml::MapReader& map, const std::string& key, double& value, double lo, double hi,
               const std::string& unit) {
  map.Optional(key, value);
  map.Check(value > lo && value < hi, key,
            "in (" + MjcfNumber(lo) + ", " + MjcfNumber(hi) + ")" + unit);
}

/// Largest |x| or |y| of a point of a world description, metres.
constexpr double kMaxCoordinateM = 5000.0;

std::vector<Eigen::Vector2d> ReadPoints(yaml::MapReader& map, const std::string& key,
                                        std::size_t min_points) {
  std::vector<std::array<double, 2>> raw;
  map.Required(key, raw);
  map.Check(raw.size() >= min_points, key,
            "a list of at least " + std::to_string(min_points) + " [x, y] points");
  // Within the largest world (extent_m <= 5000 m): a point beyond it is a typo, and paths are
  // sampled along their length, so a far point would be millions of samples.
  for (const auto& p : raw) {
    map.Check(std::abs(p[0]) <= kMaxCoordinateM && std::abs(p[1]) <= kMaxCoordinateM, key,
              "points with |x| and |y| at most " + std::to_string(int(kMaxCoordinateM)) + " m");
  }
  std::vector<Eigen::Vector2d> points;
  for (const auto& p : raw) points.emplace_back(p[0], p[1]);
  return points;
}

void ReadColour(yaml::MapReader& map, std::array<double, 3>& colour) {
  map.Optional("colour", colour);
  map.Check(std::ranges::all_of(colour, [](double c) { return c >= 0 && c <= 1; }), "colour",
            "three values in [0, 1]");
}

/// Reads one object's fields, kind by kind. A `prototype` (of a generator) has no position: the
/// generator places it. Each kind reads only its own fields, so a field of another kind is
/// reported as unknown.
class ObjectReader {
 public:
  ObjectReader(yaml::MapReader& map, bool prototype) : map_(map), prototype_(prototype) {}

  SceneObject Read() {
    ReadKind();
    switch (object_.kind) {
      case Kind::kBox:
        Box();
        break;
      case Kind::kBuilding:
        Building();
        break;
      case Kind::kSphere:
        Sphere();
        break;
      case Kind::kPole:
        Pole();
        break;
      case Kind::kLamp:
        Lamp();
        break;
      case Kind::kTree:
        Tree();
        break;
      case Kind::kBush:
        Bush();
        break;
      case Kind::kRock:
        Rock();
        break;
      case Kind::kCar:
        Car();
        break;
      case Kind::kFence:
        Fence();
        break;
      case Kind::kTallGrass:
        TallGrass();
        break;
      case Kind::kRoad:
        Road();
        break;
      case Kind::kMarking:
        Marking();
        break;
    }
    if (prototype_) {
      map_.Check(object_.kind != Kind::kRoad && object_.kind != Kind::kFence, "kind",
                 "an object a generator can place (not a road or a fence)");
    }
    map_.Finish();
    return object_;
  }

 private:
  void ReadKind() {
    std::string kind;
    map_.Required("kind", kind);
    map_.Optional("name", object_.name);
    std::string allowed = "one of";
    bool found = false;
    for (const auto& [k, name] : KindNames()) {
      allowed += " " + name;
      if (name == kind) {
        object_.kind = k;
        found = true;
      }
    }
    map_.Check(found, "kind", allowed);
  }

  /// A position on the ground, [x, y].
  void ReadXy() {
    if (prototype_) return;
    std::array<double, 2> xy{};
    map_.Required("position", xy);
    object_.position = {xy[0], xy[1], 0.0};
  }

  /// A position in space, [x, y, z].
  void ReadXyz() {
    if (!prototype_) map_.Required("position", object_.position);
  }

  /// The three lengths of a box, each above min_m, and its yaw.
  void ReadSizeAndYaw(double min_m, const std::string& expected) {
    map_.Required("size", object_.size);
    map_.Optional("yaw_deg", object_.yaw_deg);
    map_.Check(std::ranges::all_of(object_.size, [&](double s) { return s > min_m && s < 500; }),
               "size", expected);
  }

  void Box() {
    ReadXyz();
    ReadSizeAndYaw(0, "three lengths in (0, 500) m");
    object_.texture = ReadTexture(map_, "texture", TextureKind::kConcrete);
  }

  void Building() {
    ReadXy();
    ReadSizeAndYaw(1, "three lengths in (1, 500) m");
    object_.texture = ReadTexture(map_, "texture", TextureKind::kFacade);
  }

  void Sphere() {
    ReadXyz();
    map_.Required("radius_m", object_.radius_m);
    map_.Check(object_.radius_m > 0 && object_.radius_m < 100, "radius_m", "in (0, 100) m");
    object_.texture = ReadTexture(map_, "texture", TextureKind::kMetal);
  }

  void Pole() {
    ReadXy();
    ReadRange(map_, "height_m", object_.height_m, 0, 100, " m");
    ReadRange(map_, "radius_m", object_.radius_m, 0, 5, " m");
    object_.texture = ReadTexture(map_, "texture", TextureKind::kMetal);
  }

  void Lamp() {
    ReadXy();
    object_.height_m = 6.0;
    object_.radius_m = 0.09;
    ReadRange(map_, "height_m", object_.height_m, 2, 30, " m");
    map_.Optional("yaw_deg", object_.yaw_deg);
    object_.texture = TextureKind::kMetal;
  }

  void Tree() {
    ReadXy();
    object_.height_m = 7.0;
    object_.radius_m = 0.2;
    ReadRange(map_, "height_m", object_.height_m, 1, 60, " m");
    ReadRange(map_, "trunk_radius_m", object_.radius_m, 0.02, 3, " m");
    ReadRange(map_, "crown_radius_m", object_.crown_radius_m, 0.2, 20, " m");
    object_.texture = TextureKind::kBark;
  }

  void Bush() {
    ReadXy();
    object_.radius_m = 0.8;
    object_.height_m = 1.0;
    ReadRange(map_, "radius_m", object_.radius_m, 0.1, 10, " m");
    ReadRange(map_, "height_m", object_.height_m, 0.1, 6, " m");
    object_.texture = TextureKind::kFoliage;
  }

  void Rock() {
    ReadXy();
    object_.radius_m = 0.6;
    ReadRange(map_, "radius_m", object_.radius_m, 0.05, 10, " m");
    object_.texture = ReadTexture(map_, "texture", TextureKind::kStone);
  }

  void Car() {
    ReadXy();
    map_.Optional("yaw_deg", object_.yaw_deg);
    ReadColour(map_, object_.colour);
    object_.texture = TextureKind::kMetal;
  }

  void Fence() {
    std::array<double, 2> from{};
    map_.Required("from", from);
    map_.Required("to", object_.to);
    object_.position = {from[0], from[1], 0.0};
    object_.height_m = 1.8;
    ReadRange(map_, "height_m", object_.height_m, 0.2, 10, " m");
    map_.Check(std::hypot(object_.to[0] - from[0], object_.to[1] - from[1]) > 0.5, "to",
               "at least 0.5 m from 'from'");
    object_.texture = TextureKind::kMetal;
  }

  void TallGrass() {
    ReadXy();
    object_.radius_m = 3.0;
    object_.height_m = 0.8;
    ReadRange(map_, "radius_m", object_.radius_m, 0.2, 30, " m");
    ReadRange(map_, "height_m", object_.height_m, 0.1, 3, " m");
    ReadRange(map_, "density_per_m2", object_.density_per_m2, 0, 20, " per m^2");
    object_.texture = TextureKind::kGrass;
  }

  void Road() {
    object_.points = ReadPoints(map_, "points", 2);
    ReadRange(map_, "width_m", object_.width_m, 1, 50, " m");
    map_.Optional("corner_radius_m", object_.corner_radius_m);
    map_.Check(object_.corner_radius_m <= 200, "corner_radius_m", "at most 200 m");
    map_.Optional("closed", object_.closed);
    map_.Optional("centre_line", object_.centre_line);
    map_.Optional("dashed", object_.dashed);
    map_.Optional("edge_lines", object_.edge_lines);
    map_.Optional("curbs", object_.curbs);
    map_.Optional("curb_gaps_m", object_.curb_gaps_m);
    map_.Check(std::ranges::all_of(object_.curb_gaps_m, [](const auto& g) { return g[1] > g[0]; }),
               "curb_gaps_m", "a list of [from, to] arc lengths with to > from");
    object_.texture = ReadTexture(map_, "texture", TextureKind::kAsphalt);
  }

  void Marking() {
    object_.points = ReadPoints(map_, "points", 2);
    object_.width_m = 0.12;
    object_.colour = {0.92, 0.92, 0.88};
    ReadRange(map_, "width_m", object_.width_m, 0.01, 5, " m");
    map_.Optional("dashed", object_.dashed);
    ReadColour(map_, object_.colour);
    object_.texture = TextureKind::kPaint;
  }

  yaml::MapReader& map_;
  bool prototype_;
  SceneObject object_;
};

SceneObject ReadObject(yaml::MapReader& map, bool prototype) {
  return ObjectReader(map, prototype).Read();
}

ObjectGenerator ReadGenerator(yaml::MapReader& map) {
  ObjectGenerator generator;
  std::string layout;
  map.Required("layout", layout);
  map.Check(layout == "scatter" || layout == "row", "layout", "scatter or row");
  generator.layout =
      layout == "scatter" ? ObjectGenerator::Layout::kScatter : ObjectGenerator::Layout::kRow;
  yaml::MapReader object = map.Child("object", true);
  generator.prototype = ReadObject(object, true);
  if (generator.layout == ObjectGenerator::Layout::kScatter) {
    map.Required("count", generator.count);
    map.Check(generator.count >= 0 && generator.count <= 5000, "count", "in [0, 5000]");
    map.Required("region", generator.region);
    map.Check(
        generator.region[2] > generator.region[0] && generator.region[3] > generator.region[1],
        "region", "[x_min, y_min, x_max, y_max] with max > min");
    map.Optional("route_clearance_m", generator.route_clearance_m);
    map.Check(generator.route_clearance_m >= 0, "route_clearance_m", ">= 0 m");
    map.Optional("min_spacing_m", generator.min_spacing_m);
    map.Check(generator.min_spacing_m >= 0, "min_spacing_m", ">= 0 m");
  } else {
    map.Required("from", generator.from);
    map.Required("to", generator.to);
    map.Required("spacing_m", generator.spacing_m);
    map.Check(generator.spacing_m > 0.1, "spacing_m", "> 0.1 m");
    map.Optional("fill", generator.fill);
    map.Check(generator.fill >= 0 && generator.fill <= 1, "fill", "in [0, 1]");
  }
  map.Optional("jitter_m", generator.jitter_m);
  map.Check(generator.jitter_m >= 0 && generator.jitter_m < 50, "jitter_m", "in [0, 50) m");
  map.Optional("scale", generator.scale);
  map.Check(generator.scale[0] > 0.05 && generator.scale[1] >= generator.scale[0] &&
                generator.scale[1] < 20,
            "scale", "[min, max] factors with 0.05 < min <= max < 20");
  map.Optional("yaw_jitter_deg", generator.yaw_jitter_deg);
  map.Finish();
  return generator;
}

}  // namespace

WorldDescription LoadWorldDescription(const std::filesystem::path& file) {
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  WorldDescription world;

  // Top-level fields.
  root.Required("name", world.name);
  root.Optional("training", world.training);
  root.Optional("seed", world.seed);
  root.Optional("extent_m", world.extent_m);
  root.Check(world.extent_m >= 5 && world.extent_m <= 5000, "extent_m", "in [5, 5000] m");
  root.Optional("texture_size_px", world.texture_size_px);
  root.Check(world.texture_size_px >= 64 && world.texture_size_px <= 2048, "texture_size_px",
             "in [64, 2048]");

  // Ground and terrain.
  yaml::MapReader ground = root.Child("ground");
  ground.Optional("size_m", world.ground_size_m);
  ground.Check(world.ground_size_m[0] >= 1 && world.ground_size_m[1] >= 1 &&
                   world.ground_size_m[0] <= 5000 && world.ground_size_m[1] <= 5000,
               "size_m", "two lengths in [1, 5000] m");
  world.ground_texture = ReadTexture(ground, "texture", world.ground_texture);
  ground.Optional("tile_m", world.ground_tile_m);
  ground.Check(world.ground_tile_m > 0.05 && world.ground_tile_m < 100, "tile_m",
               "in (0.05, 100) m");
  yaml::MapReader terrain = ground.Child("terrain");
  TerrainDescription& t = world.terrain;
  terrain.Optional("amplitude_m", t.amplitude_m);
  terrain.Check(t.amplitude_m >= 0 && t.amplitude_m <= 50, "amplitude_m", "in [0, 50] m");
  ReadRange(terrain, "wavelength_m", t.wavelength_m, 1, 1000, " m");
  ReadRange(terrain, "resolution_m", t.resolution_m, 0.05, 10, " m");
  terrain.Optional("octaves", t.octaves);
  terrain.Check(t.octaves >= 1 && t.octaves <= 6, "octaves", "in [1, 6]");
  terrain.Finish();
  if (!t.flat()) {
    const double cells = (world.ground_size_m[0] / t.resolution_m + 1) *
                         (world.ground_size_m[1] / t.resolution_m + 1);
    ground.Check(cells <= 4e6, "terrain", "at most 4 million grid points (size / resolution)");
  }
  ground.Finish();

  // Route.
  yaml::MapReader route = root.Child("route", true);
  RouteDescription& r = world.route;
  r.points = ReadPoints(route, "points", 2);
  route.Optional("closed", r.closed);
  route.Optional("corner_radius_m", r.corner_radius_m);
  route.Check(r.corner_radius_m >= 0 && r.corner_radius_m <= 100, "corner_radius_m",
              "in [0, 100] m");
  ReadRange(route, "width_m", r.width_m, 0.5, 20, " m");
  if (route.Has("surface")) {
    std::string surface;
    route.Required("surface", surface);
    if (surface == "none") {
      r.surface.reset();
    } else {
      r.surface = ReadTexture(route, "surface", TextureKind::kGravel);
    }
  }
  try {
    Route check(SmoothRoute(r.points, r.closed, r.corner_radius_m, 0.5));
  } catch (const InputError& e) {
    route.Fail("points", std::string("is not a valid path: ") + e.what());
  }
  route.Finish();

  // Objects and generators.
  for (yaml::MapReader& object : root.ChildList("objects")) {
    world.objects.push_back(ReadObject(object, false));
  }
  for (yaml::MapReader& generator : root.ChildList("generate")) {
    world.generators.push_back(ReadGenerator(generator));
  }
  root.Finish();
  return world;
}

std::filesystem::path ShippedWorldsDir() {
  if (const char* dir = std::getenv("VTRB_WORLDS_DIR"); dir != nullptr && *dir != '\0') return dir;
  return VTRB_SHIPPED_WORLDS_DIR;
}

std::vector<std::string> ShippedWorldNames() {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(ShippedWorldsDir(), error)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path ResolveWorldFile(const std::string& name_or_file) {
  // A path: anything with a directory part or a YAML extension.
  const std::filesystem::path as_path(name_or_file);
  const bool looks_like_file = name_or_file.find('/') != std::string::npos ||
                               as_path.extension() == ".yaml" || as_path.extension() == ".yml";
  // (A name the file system cannot look up, too long say, is one it does not have.)
  std::error_code error;
  if (looks_like_file) {
    if (!std::filesystem::is_regular_file(as_path, error)) {
      throw InputError(name_or_file + ": world file not found");
    }
    return as_path;
  }

  // A name: one of the shipped worlds.
  const std::filesystem::path shipped = ShippedWorldsDir() / (name_or_file + ".yaml");
  if (std::filesystem::is_regular_file(shipped, error)) return shipped;
  std::string known;
  for (const auto& n : ShippedWorldNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown world '" + name_or_file + "' (shipped worlds: " + known + ")");
}

}  // namespace vtrb::scenes
