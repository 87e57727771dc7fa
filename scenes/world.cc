#include "scenes/world.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "robot/atomic_file.h"
#include "robot/check.h"
#include "robot/input_error.h"
#include "robot/mjcf_text.h"
#include "scenes/yaml_reader.h"

#ifndef VTRB_SHIPPED_WORLDS_DIR
#error "VTRB_SHIPPED_WORLDS_DIR must name the scenes/worlds directory"
#endif

namespace vtrb::scenes {
namespace {

/// Real-world size of one texture tile, metres, by kind.
double TileMetres(TextureKind kind) {
  switch (kind) {
    case TextureKind::kBrick:
      return 1.2;
    case TextureKind::kBark:
      return 1.0;
    case TextureKind::kMetal:
      return 1.0;
    case TextureKind::kGravel:
      return 2.0;
    case TextureKind::kFoliage:
      return 2.0;
    default:
      return 4.0;
  }
}

std::string MaterialName(TextureKind kind) { return "mat_" + std::string(TextureName(kind)); }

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

SceneObject ReadObject(yaml::MapReader& map) {
  SceneObject object;
  std::string kind;
  map.Required("kind", kind);
  map.Optional("name", object.name);
  const std::map<std::string, SceneObject::Kind> kinds = {{"box", SceneObject::Kind::kBox},
                                                          {"pole", SceneObject::Kind::kPole},
                                                          {"tree", SceneObject::Kind::kTree},
                                                          {"fence", SceneObject::Kind::kFence},
                                                          {"sphere", SceneObject::Kind::kSphere}};
  map.Check(kinds.contains(kind), "kind", "one of box, pole, tree, fence, sphere");
  object.kind = kinds.at(kind);

  // Each kind reads only its own fields, so a field of another kind is reported as unknown.
  switch (object.kind) {
    case SceneObject::Kind::kBox:
      map.Required("position", object.position);
      map.Required("size", object.size);
      map.Optional("yaw_deg", object.yaw_deg);
      map.Check(std::ranges::all_of(object.size, [](double s) { return s > 0 && s < 500; }), "size",
                "three lengths in (0, 500) m");
      object.texture = ReadTexture(map, "texture", TextureKind::kConcrete);
      break;
    case SceneObject::Kind::kSphere:
      map.Required("position", object.position);
      map.Required("radius_m", object.radius_m);
      map.Check(object.radius_m > 0 && object.radius_m < 100, "radius_m", "in (0, 100) m");
      object.texture = ReadTexture(map, "texture", TextureKind::kMetal);
      break;
    case SceneObject::Kind::kPole: {
      std::array<double, 2> xy{};
      map.Required("position", xy);
      object.position = {xy[0], xy[1], 0.0};
      map.Optional("height_m", object.height_m);
      map.Optional("radius_m", object.radius_m);
      map.Check(object.height_m > 0 && object.height_m < 100, "height_m", "in (0, 100) m");
      map.Check(object.radius_m > 0 && object.radius_m < 5, "radius_m", "in (0, 5) m");
      object.texture = ReadTexture(map, "texture", TextureKind::kMetal);
      break;
    }
    case SceneObject::Kind::kTree: {
      std::array<double, 2> xy{};
      map.Required("position", xy);
      object.position = {xy[0], xy[1], 0.0};
      object.height_m = 7.0;
      object.radius_m = 0.2;
      map.Optional("height_m", object.height_m);
      map.Optional("trunk_radius_m", object.radius_m);
      map.Optional("crown_radius_m", object.crown_radius_m);
      map.Check(object.height_m > 1 && object.height_m < 60, "height_m", "in (1, 60) m");
      map.Check(object.radius_m > 0.02 && object.radius_m < 3, "trunk_radius_m", "in (0.02, 3) m");
      map.Check(object.crown_radius_m > 0.2 && object.crown_radius_m < 20, "crown_radius_m",
                "in (0.2, 20) m");
      break;
    }
    case SceneObject::Kind::kFence: {
      std::array<double, 2> from{};
      map.Required("from", from);
      map.Required("to", object.to);
      object.position = {from[0], from[1], 0.0};
      object.height_m = 1.8;
      map.Optional("height_m", object.height_m);
      map.Check(object.height_m > 0.2 && object.height_m < 10, "height_m", "in (0.2, 10) m");
      map.Check(std::hypot(object.to[0] - from[0], object.to[1] - from[1]) > 0.5, "to",
                "at least 0.5 m from 'from'");
      object.texture = TextureKind::kMetal;
      break;
    }
  }
  map.Finish();
  return object;
}

/// Appends the MJCF of one object to `out`; `index` makes default names unique.
void EmitObject(const SceneObject& object, std::size_t index, std::uint64_t seed,
                std::ostringstream& out) {
  const std::string name = "obj_" + (object.name.empty() ? std::to_string(index) : object.name);
  const auto& p = object.position;
  switch (object.kind) {
    case SceneObject::Kind::kBox:
      out << "    <geom name=\"" << name << "\" type=\"box\" size=\""
          << MjcfVector(0.5 * object.size[0], 0.5 * object.size[1], 0.5 * object.size[2])
          << "\" pos=\"" << MjcfVector(p[0], p[1], p[2]) << "\" euler=\"0 0 "
          << MjcfNumber(object.yaw_deg) << "\" material=\"" << MaterialName(object.texture)
          << "\"/>\n";
      break;
    case SceneObject::Kind::kSphere:
      out << "    <geom name=\"" << name << "\" type=\"sphere\" size=\""
          << MjcfNumber(object.radius_m) << "\" pos=\"" << MjcfVector(p[0], p[1], p[2])
          << "\" material=\"" << MaterialName(object.texture) << "\"/>\n";
      break;
    case SceneObject::Kind::kPole:
      out << "    <geom name=\"" << name << "\" type=\"cylinder\" size=\""
          << MjcfNumber(object.radius_m) << "\" fromto=\"" << MjcfVector(p[0], p[1], 0) << " "
          << MjcfVector(p[0], p[1], object.height_m) << "\" material=\""
          << MaterialName(object.texture) << "\"/>\n";
      break;
    case SceneObject::Kind::kTree: {
      // Trunk up to the crown's base, then a few overlapping foliage ellipsoids placed by the seed.
      const double crown_base = 0.45 * object.height_m;
      out << "    <geom name=\"" << name << "_trunk\" type=\"cylinder\" size=\""
          << MjcfNumber(object.radius_m) << "\" fromto=\"" << MjcfVector(p[0], p[1], 0) << " "
          << MjcfVector(p[0], p[1], crown_base + 0.3 * (object.height_m - crown_base))
          << "\" material=\"" << MaterialName(TextureKind::kBark) << "\"/>\n";
      const double r = object.crown_radius_m;
      const double crown_mid = 0.5 * (crown_base + object.height_m);
      const double half_height = 0.5 * (object.height_m - crown_base);
      for (int k = 0; k < 4; ++k) {
        // Deterministic offsets from a per-tree hash.
        const std::uint64_t h = (seed + index * 7919 + k * 104729) * 0x9e3779b97f4a7c15ULL;
        const double a = 2.0 * std::numbers::pi * ((h >> 8) % 1000) / 1000.0;
        const double d = (k == 0 ? 0.0 : 0.45 * r);
        const double dz =
            (k == 0 ? 0.0 : (static_cast<double>((h >> 20) % 1000) / 1000.0 - 0.5) * half_height);
        const double s = (k == 0 ? 1.0 : 0.7);
        out << "    <geom name=\"" << name << "_crown" << k
            << "\" type=\"ellipsoid\" contype=\"0\" conaffinity=\"0\" group=\"2\" size=\""
            << MjcfVector(s * r, s * r, s * half_height) << "\" pos=\""
            << MjcfVector(p[0] + d * std::cos(a), p[1] + d * std::sin(a), crown_mid + dz)
            << "\" material=\"" << MaterialName(TextureKind::kFoliage) << "\"/>\n";
      }
      break;
    }
    case SceneObject::Kind::kFence: {
      // Posts every 2.5 m, a top rail and a mid rail.
      const Eigen::Vector2d a(p[0], p[1]);
      const Eigen::Vector2d b(object.to[0], object.to[1]);
      const double length = (b - a).norm();
      const int posts = static_cast<int>(std::ceil(length / 2.5)) + 1;
      for (int k = 0; k < posts; ++k) {
        const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / (posts - 1));
        out << "    <geom name=\"" << name << "_post" << k << "\" type=\"cylinder\" size=\"0.035\" "
            << "fromto=\"" << MjcfVector(q.x(), q.y(), 0) << " "
            << MjcfVector(q.x(), q.y(), object.height_m) << "\" material=\""
            << MaterialName(TextureKind::kMetal) << "\"/>\n";
      }
      for (double h : {object.height_m - 0.02, 0.5 * object.height_m}) {
        out << "    <geom name=\"" << name << "_rail" << MjcfNumber(h) << "\" type=\"capsule\" "
            << "size=\"0.02\" contype=\"0\" conaffinity=\"0\" group=\"2\" fromto=\""
            << MjcfVector(a.x(), a.y(), h) << " " << MjcfVector(b.x(), b.y(), h) << "\" material=\""
            << MaterialName(TextureKind::kMetal) << "\"/>\n";
      }
      break;
    }
  }
}

}  // namespace

Route::Route(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw InputError("route: needs at least two points");
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double step = (points_[i] - points_[i - 1]).norm();
    if (step < 1e-6) {
      throw InputError("route: points " + std::to_string(i - 1) + " and " + std::to_string(i) +
                       " coincide");
    }
    cumulative_.push_back(cumulative_.back() + step);
  }
}

std::size_t Route::SegmentAt(double distance_m) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), distance_m);
  const auto index = static_cast<std::size_t>(std::distance(cumulative_.begin(), it));
  return std::clamp<std::size_t>(index, 1, points_.size() - 1) - 1;
}

Eigen::Vector2d Route::PointAt(double distance_m) const {
  const double s = std::clamp(distance_m, 0.0, Length());
  const std::size_t i = SegmentAt(s);
  const double t = (s - cumulative_[i]) / (cumulative_[i + 1] - cumulative_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

double Route::HeadingAt(double distance_m) const {
  const std::size_t i = SegmentAt(std::clamp(distance_m, 0.0, Length()));
  const Eigen::Vector2d d = points_[i + 1] - points_[i];
  return std::atan2(d.y(), d.x());
}

WorldDescription LoadWorldDescription(const std::filesystem::path& file) {
  yaml::MapReader root(yaml::LoadFile(file), file.string(), "");
  WorldDescription world;

  // Top-level fields.
  root.Required("name", world.name);
  int seed = 1;
  root.Optional("seed", seed);
  root.Check(seed >= 0, "seed", "a non-negative integer");
  world.seed = static_cast<std::uint64_t>(seed);
  root.Optional("extent_m", world.extent_m);
  root.Check(world.extent_m >= 5 && world.extent_m <= 5000, "extent_m", "in [5, 5000] m");
  root.Optional("texture_size_px", world.texture_size_px);
  root.Check(world.texture_size_px >= 64 && world.texture_size_px <= 2048, "texture_size_px",
             "in [64, 2048]");

  // Ground.
  yaml::MapReader ground = root.Child("ground");
  ground.Optional("size_m", world.ground_size_m);
  ground.Check(world.ground_size_m[0] >= 1 && world.ground_size_m[1] >= 1, "size_m",
               "two lengths >= 1 m");
  world.ground_texture = ReadTexture(ground, "texture", world.ground_texture);
  ground.Optional("tile_m", world.ground_tile_m);
  ground.Check(world.ground_tile_m > 0.05 && world.ground_tile_m < 100, "tile_m",
               "in (0.05, 100) m");
  ground.Finish();

  // Route.
  std::vector<std::array<double, 2>> route;
  root.Required("route", route);
  root.Check(route.size() >= 2, "route", "a list of at least two [x, y] points");
  for (const auto& p : route) world.route.emplace_back(p[0], p[1]);
  try {
    Route check(world.route);
  } catch (const InputError& e) {
    root.Fail("route", std::string("is not a valid path: ") + e.what());
  }

  // Objects.
  for (yaml::MapReader& object : root.ChildList("objects")) {
    world.objects.push_back(ReadObject(object));
  }
  root.Finish();
  return world;
}

std::filesystem::path ShippedWorldsDir() {
  if (const char* dir = std::getenv("VTRB_WORLDS_DIR"); dir != nullptr && *dir != '\0') return dir;
  return VTRB_SHIPPED_WORLDS_DIR;
}

std::filesystem::path ResolveWorldFile(const std::string& name_or_file) {
  // A path: anything with a directory part or a YAML extension.
  const std::filesystem::path as_path(name_or_file);
  const bool looks_like_file = name_or_file.find('/') != std::string::npos ||
                               as_path.extension() == ".yaml" || as_path.extension() == ".yml";
  if (looks_like_file) {
    if (!std::filesystem::is_regular_file(as_path)) {
      throw InputError(name_or_file + ": world file not found");
    }
    return as_path;
  }

  // A name: one of the shipped worlds.
  const std::filesystem::path shipped = ShippedWorldsDir() / (name_or_file + ".yaml");
  if (std::filesystem::is_regular_file(shipped)) return shipped;
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(ShippedWorldsDir(), error)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown world '" + name_or_file + "' (shipped worlds: " + known + ")");
}

GeneratedWorld GenerateWorld(const WorldDescription& description,
                             const std::filesystem::path& directory) {
  // Textures used by the world: the ground's, the objects', and those trees and fences always use.
  std::vector<TextureKind> used = {description.ground_texture, TextureKind::kGravel};
  for (const SceneObject& object : description.objects) {
    used.push_back(object.texture);
    if (object.kind == SceneObject::Kind::kTree) {
      used.push_back(TextureKind::kBark);
      used.push_back(TextureKind::kFoliage);
    }
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());

  // Write each texture as PNG (deterministic encoder settings) and declare it with its material.
  std::filesystem::create_directories(directory / "textures");
  std::ostringstream assets;
  for (TextureKind kind : used) {
    const robot::RgbImage image = MakeTexture(kind, description.texture_size_px, description.seed);
    cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.pixels.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> png;
    VTRB_CHECK(cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 6}));
    const std::string file = "textures/" + std::string(TextureName(kind)) + ".png";
    WriteFileAtomically(directory / file,
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    const double tile =
        kind == description.ground_texture ? description.ground_tile_m : TileMetres(kind);
    assets << "    <texture name=\"tex_" << TextureName(kind) << "\" type=\"2d\" file=\"" << file
           << "\"/>\n"
           << "    <material name=\"" << MaterialName(kind) << "\" texture=\"tex_"
           << TextureName(kind) << "\" texrepeat=\"" << MjcfNumber(1.0 / tile) << " "
           << MjcfNumber(1.0 / tile)
           << "\" texuniform=\"true\" specular=\"0.05\" shininess=\"0.05\"/>\n";
  }

  // Ground plane, finely gridded so that per-vertex lighting (spotlights) shows on it.
  std::ostringstream body;
  body << "    <geom name=\"ground\" type=\"plane\" size=\""
       << MjcfVector(0.5 * description.ground_size_m[0], 0.5 * description.ground_size_m[1], 1.0)
       << "\" material=\"" << MaterialName(description.ground_texture)
       << "\" condim=\"3\" friction=\"0.5 0.005 0.0001\"/>\n";

  // The route as a gravel track: thin visual-only strips with discs at the joints.
  const Route route(description.route);
  const double track_half_width = 1.1;
  for (std::size_t i = 0; i + 1 < route.points().size(); ++i) {
    const Eigen::Vector2d a = route.points()[i];
    const Eigen::Vector2d b = route.points()[i + 1];
    const Eigen::Vector2d mid = 0.5 * (a + b);
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x()) * 180.0 / std::numbers::pi;
    body << "    <geom name=\"track" << i
         << "\" type=\"box\" contype=\"0\" conaffinity=\"0\" group=\"2\" size=\""
         << MjcfVector(0.5 * (b - a).norm(), track_half_width, 0.008) << "\" pos=\""
         << MjcfVector(mid.x(), mid.y(), 0.0) << "\" euler=\"0 0 " << MjcfNumber(yaw)
         << "\" material=\"" << MaterialName(TextureKind::kGravel) << "\"/>\n";
  }

  // Objects.
  for (std::size_t i = 0; i < description.objects.size(); ++i) {
    EmitObject(description.objects[i], i, description.seed, body);
  }

  return GeneratedWorld{.name = description.name,
                        .directory = directory,
                        .assets_xml = assets.str(),
                        .worldbody_xml = body.str(),
                        .extent_m = description.extent_m,
                        .route = route};
}

}  // namespace vtrb::scenes
