#include "scenes/world.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "robot/input_error.h"

namespace vtrb::scenes {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "vtrbench_tests" / ("scenes_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// The message of the InputError that loading `yaml` raises ("" if none).
std::string LoadError(const std::string& yaml) {
  const auto file = WriteFile(TempDir("error") / "bad_world.yaml", yaml);
  try {
    LoadWorldDescription(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kMinimal = "name: tiny\nroute: {points: [[0, 0], [10, 0]]}\n";

TEST(Route, LengthPointsAndHeadings) {
  const Route route({{0, 0}, {10, 0}, {10, 5}});
  EXPECT_DOUBLE_EQ(route.Length(), 15.0);
  EXPECT_TRUE(route.PointAt(4.0).isApprox(Eigen::Vector2d(4, 0)));
  EXPECT_TRUE(route.PointAt(12.0).isApprox(Eigen::Vector2d(10, 2)));
  EXPECT_NEAR(route.HeadingAt(3.0), 0.0, 1e-12);
  EXPECT_NEAR(route.HeadingAt(11.0), M_PI / 2, 1e-12);
  EXPECT_TRUE(route.PointAt(99.0).isApprox(Eigen::Vector2d(10, 5)));
  EXPECT_THROW(Route({{1, 1}}), InputError);
  EXPECT_THROW(Route({{1, 1}, {1, 1}}), InputError);
}

TEST(WorldDescription, ShippedProvingGroundLoads) {
  const WorldDescription world = LoadWorldDescription(ResolveWorldFile("proving_ground"));
  EXPECT_EQ(world.name, "proving_ground");
  EXPECT_GE(world.objects.size(), 10u);
  EXPECT_GT(Route(SmoothRoute(world.route.points, false, 4.0, 0.5)).Length(), 150.0);
}

TEST(WorldDescription, UnknownNameListsTheShippedWorlds) {
  try {
    ResolveWorldFile("atlantis");
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("atlantis"), std::string::npos);
    EXPECT_NE(message.find("proving_ground"), std::string::npos) << message;
  }
  EXPECT_THROW(ResolveWorldFile("/no/such/world.yaml"), InputError);
}

TEST(WorldDescription, ErrorsNameFileLineAndField) {
  // Unknown key, on line 3.
  std::string message = LoadError(std::string(kMinimal) + "colour: blue\n");
  EXPECT_NE(message.find("bad_world.yaml:3:1"), std::string::npos) << message;
  EXPECT_NE(message.find("colour"), std::string::npos) << message;
  // Wrong type.
  message = LoadError(std::string(kMinimal) + "seed: lots\n");
  EXPECT_NE(message.find("bad_world.yaml:3:"), std::string::npos) << message;
  EXPECT_NE(message.find("'seed'"), std::string::npos) << message;
  // Out of range, nested.
  message = LoadError(std::string(kMinimal) + "ground:\n  tile_m: -2\n");
  EXPECT_NE(message.find("bad_world.yaml:4:"), std::string::npos) << message;
  EXPECT_NE(message.find("ground.tile_m"), std::string::npos) << message;
  // A field of another object kind.
  message = LoadError(std::string(kMinimal) +
                      "objects:\n  - {kind: box, position: [0, 0, 1], size: [1, 1, 1], "
                      "crown_radius_m: 2}\n");
  EXPECT_NE(message.find("objects[0].crown_radius_m"), std::string::npos) << message;
  // Bad texture name lists the allowed ones.
  message = LoadError(std::string(kMinimal) + "ground: {texture: plaid}\n");
  EXPECT_NE(message.find("grass"), std::string::npos) << message;
  // Missing required field, and YAML syntax errors.
  EXPECT_NE(LoadError("name: x\n").find("'route'"), std::string::npos);
  EXPECT_NE(LoadError("name: [unclosed\n").find("bad_world.yaml:"), std::string::npos);
  EXPECT_EQ(LoadError(kMinimal), "");
}

TEST(GenerateWorld, SameDescriptionSameFilesOtherSeedOtherFiles) {
  WorldDescription description = LoadWorldDescription(ResolveWorldFile("proving_ground"));
  description.texture_size_px = 128;
  const GeneratedWorld a = GenerateWorld(description, TempDir("gen_a"));
  const GeneratedWorld b = GenerateWorld(description, TempDir("gen_b"));
  description.seed += 1;
  const GeneratedWorld c = GenerateWorld(description, TempDir("gen_c"));
  EXPECT_EQ(a.worldbody_xml, b.worldbody_xml);
  EXPECT_EQ(a.assets_xml, b.assets_xml);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(a.directory / "textures")) {
    const auto name = entry.path().filename();
    EXPECT_EQ(ReadFile(entry.path()), ReadFile(b.directory / "textures" / name)) << name;
    EXPECT_NE(ReadFile(entry.path()), ReadFile(c.directory / "textures" / name)) << name;
    ++files;
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace vtrb::scenes
