#include "scenes/world.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "robot/util/input_error.h"
#include "scenes/drivability.h"
#include "tests/fresh_dir.h"

namespace vtrb::scenes {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  return vtrb::testing::FreshDir("scenes_" + name);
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

/// The message of the InputError that loading `yaml` raises ("" if none). The file goes in a
/// folder of the calling test's own: ctest -j runs the tests of this file in parallel processes.
std::string LoadError(const std::string& yaml) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto file = WriteFile(TempDir("error_" + test) / "bad_world.yaml", yaml);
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
  // A route point far outside any world (found by fuzzing: the path's sampling ran out of memory).
  EXPECT_NE(LoadError("name: x\nroute: {points: [[0, 0], [884529056, 45]]}\n")
                .find("field 'route.points' must be points with |x| and |y| at most 5000 m"),
            std::string::npos);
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

TEST(SmoothRoute, CornersBecomeArcsOfTheRadius) {
  // A 10 m square with 2 m corner arcs: four straights of 6 m and four quarter circles.
  const Route loop(SmoothRoute({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, true, 2.0, 0.1));
  EXPECT_NEAR(loop.Length(), 4 * 6.0 + 2 * M_PI * 2.0, 0.01);
  EXPECT_NEAR(loop.MaxCurvature(), 0.5, 0.02);
  // A closed route starts mid-way along its first leg and comes back to the same point.
  EXPECT_TRUE(loop.PointAt(0).isApprox(Eigen::Vector2d(5, 0)));
  EXPECT_LT((loop.PointAt(loop.Length()) - loop.PointAt(0)).norm(), 1e-9);
  EXPECT_NEAR(loop.HeadingAt(0.5), 0.0, 1e-9);
  EXPECT_NEAR(loop.CurvatureAt(1.0), 0.0, 1e-9);               // on the first straight
  EXPECT_NEAR(loop.CurvatureAt(3.0 + 0.5 * M_PI), 0.5, 0.02);  // mid-corner, turning left
  // A short leg limits the radius; no radius keeps the corner; a reversal is refused.
  const Route tight(SmoothRoute({{0, 0}, {2, 0}, {2, 10}}, false, 5.0, 0.05));
  EXPECT_NEAR(tight.MaxCurvature(), 1.0, 0.05);  // radius 1 m: half the 2 m leg
  EXPECT_EQ(SmoothRoute({{0, 0}, {5, 0}, {5, 5}}, false, 0.0, 10.0).size(), 3u);
  EXPECT_THROW(SmoothRoute({{0, 0}, {5, 0}, {1, 0}}, false, 1.0, 0.5), InputError);
}

TEST(Terrain, SmoothBoundedAndSeeded) {
  const TerrainDescription hills{.amplitude_m = 1.0, .wavelength_m = 20, .resolution_m = 0.5};
  const TerrainGrid a(hills, {60, 40}, 7);
  const TerrainGrid b(hills, {60, 40}, 7);
  const TerrainGrid c(hills, {60, 40}, 8);
  // Octaves of amplitude 1, 1/2, 1/4: heights within +-1.75 m; real relief.
  EXPECT_LT(a.max_height(), 1.75);
  EXPECT_GT(a.min_height(), -1.75);
  EXPECT_GT(a.max_height() - a.min_height(), 0.5);
  EXPECT_EQ(a.rows(), 81);
  EXPECT_EQ(a.cols(), 121);
  EXPECT_EQ(a.HeightAt(3.3, -4.1), b.HeightAt(3.3, -4.1));
  EXPECT_NE(a.HeightAt(3.3, -4.1), c.HeightAt(3.3, -4.1));
  // Bilinear between grid points, consistent with the gradient.
  const double h = 1e-3;
  const Eigen::Vector2d g = a.GradientAt(10.1, 5.2);
  EXPECT_NEAR(g.x(), (a.HeightAt(10.1 + 0.1, 5.2) - a.HeightAt(10.1 - 0.1, 5.2)) / 0.2, 0.05);
  EXPECT_NEAR(a.HeightAt(10.1 + h, 5.2), a.HeightAt(10.1, 5.2), 0.01);
  // MuJoCo's binary heightfield: a header of rows and columns, then heights in [0, 1].
  const auto file = TempDir("terrain") / "terrain.bin";
  a.WriteMujocoHeightfield(file);
  const std::string bytes = ReadFile(file);
  ASSERT_EQ(bytes.size(), 8 + 4u * 81 * 121);
  std::int32_t header[2];
  std::memcpy(header, bytes.data(), 8);
  EXPECT_EQ(header[0], 81);
  EXPECT_EQ(header[1], 121);
  float first = 0;
  std::memcpy(&first, bytes.data() + 8, 4);
  EXPECT_NEAR(first * (a.max_height() - a.min_height()) + a.min_height(), a.HeightAt(-30, -20),
              1e-5);
}

TEST(Footprint, DistanceToCirclesAndRotatedRectangles) {
  Footprint circle;
  circle.centre = {1, 1};
  circle.radius_m = 0.5;
  EXPECT_NEAR(circle.DistanceTo({4, 5}), 4.5, 1e-12);
  Footprint rect;
  rect.centre = {0, 0};
  rect.half_size_m = {2, 1};
  rect.yaw_rad = M_PI / 2;  // long side along y
  EXPECT_NEAR(rect.DistanceTo({3, 0}), 2.0, 1e-9);
  EXPECT_NEAR(rect.DistanceTo({0, 3}), 1.0, 1e-9);
  EXPECT_NEAR(rect.DistanceTo({0, 0}), -1.0, 1e-9);
  EXPECT_NEAR(rect.DistanceTo({4, 5}), std::hypot(3.0, 3.0), 1e-9);
}

/// A shipped world's description with small textures (fast; the layout is unchanged).
WorldDescription Shipped(const std::string& name) {
  WorldDescription description = LoadWorldDescription(ResolveWorldFile(name));
  description.texture_size_px = 64;
  return description;
}

TEST(Generators, ScatterKeepsClearOfTheRouteAndEachOther) {
  WorldDescription description = Shipped("offroad");
  const std::vector<SceneObject> objects = ExpandObjects(description);
  const Route route(SmoothRoute(description.route.points, true, 12.0, 0.5));
  std::size_t trees = 0;
  for (const SceneObject& o : objects) {
    if (o.kind != SceneObject::Kind::kTree) continue;
    ++trees;
    double nearest = 1e9;
    for (const auto& p : route.points()) {
      nearest = std::min(nearest, (p - Eigen::Vector2d(o.position[0], o.position[1])).norm());
    }
    EXPECT_GT(nearest, 5.9);
  }
  EXPECT_GE(trees, 60u);
  // Another seed: another layout of the generated objects; the same seed: the same.
  EXPECT_EQ(ExpandObjects(description)[20].position, objects[20].position);
  description.seed += 1;
  const std::vector<SceneObject> other = ExpandObjects(description);
  int moved = 0;
  for (std::size_t i = description.objects.size(); i < std::min(objects.size(), other.size());
       ++i) {
    moved += objects[i].position != other[i].position;
  }
  EXPECT_GT(moved, 100);
}

TEST(ShippedWorlds, EveryRouteIsDrivableAndAsLongAsDescribed) {
  // Route lengths of the worlds the paths are modelled on, with a tolerance.
  const std::map<std::string, std::pair<double, double>> lengths = {
      {"campus", {255, 275}},        {"field", {265, 285}},        {"parking_lot", {210, 230}},
      {"offroad", {380, 395}},       {"train_meadow", {250, 265}}, {"train_yard", {200, 215}},
      {"proving_ground", {150, 200}}};
  for (const std::string& name : ShippedWorldNames()) {
    SCOPED_TRACE(name);
    const GeneratedWorld world = GenerateWorld(Shipped(name), TempDir("drive_" + name));
    const DrivabilityReport report = CheckDrivability(world, {});
    for (const auto& problem : report.problems) ADD_FAILURE() << problem;
    EXPECT_GE(report.min_clearance_m, 0.97);
    ASSERT_TRUE(lengths.contains(name));
    EXPECT_GE(report.length_m, lengths.at(name).first);
    EXPECT_LE(report.length_m, lengths.at(name).second);
    EXPECT_GE(world.obstacles.size(), 10u);
  }
}

TEST(ShippedWorlds, TrainingWorldsShareNoLayoutWithTestWorlds) {
  // Training worlds are named train_*. None shares a seed, a route or placed objects with a test
  // world: fewer than a tenth of its objects have one of the same kind within 2 m in any test
  // world (worlds share a coordinate origin, so a few coincidences are possible).
  std::vector<WorldDescription> test_worlds;
  std::vector<WorldDescription> train_worlds;
  for (const std::string& name : ShippedWorldNames()) {
    (name.starts_with("train_") ? train_worlds : test_worlds).push_back(Shipped(name));
  }
  ASSERT_GE(train_worlds.size(), 2u);
  ASSERT_GE(test_worlds.size(), 4u);
  for (const WorldDescription& train : train_worlds) {
    const std::vector<SceneObject> train_objects = ExpandObjects(train);
    for (const WorldDescription& test : test_worlds) {
      SCOPED_TRACE(train.name + " vs " + test.name);
      EXPECT_NE(train.seed, test.seed);
      EXPECT_NE(train.route.points, test.route.points);
      const std::vector<SceneObject> test_objects = ExpandObjects(test);
      int shared = 0;
      for (const SceneObject& a : train_objects) {
        shared += std::ranges::any_of(test_objects, [&](const SceneObject& b) {
          return a.kind == b.kind &&
                 std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1]) < 2.0;
        });
      }
      EXPECT_LT(shared, 0.1 * train_objects.size());
    }
  }
}

TEST(ShippedWorlds, GenerationIsByteIdenticalForASeed) {
  WorldDescription description = Shipped("offroad");
  const GeneratedWorld a = GenerateWorld(description, TempDir("same_a"));
  const GeneratedWorld b = GenerateWorld(description, TempDir("same_b"));
  EXPECT_EQ(a.worldbody_xml, b.worldbody_xml);
  EXPECT_EQ(a.assets_xml, b.assets_xml);
  EXPECT_EQ(ReadFile(a.directory / "terrain.bin"), ReadFile(b.directory / "terrain.bin"));
  description.seed += 1;
  const GeneratedWorld c = GenerateWorld(description, TempDir("same_c"));
  EXPECT_NE(a.worldbody_xml, c.worldbody_xml);
  EXPECT_NE(ReadFile(a.directory / "terrain.bin"), ReadFile(c.directory / "terrain.bin"));
}

TEST(WorldDescription, NewKindsAndGeneratorsReportTheirFields) {
  // A generator's unknown field, a wrong type inside the terrain, and a bad curb gap.
  std::string message = LoadError(std::string(kMinimal) +
                                  "generate:\n  - {layout: scatter, object: {kind: tree}, "
                                  "count: 3, region: [0, 0, 5, 5], colour: red}\n");
  EXPECT_NE(message.find("bad_world.yaml:4:"), std::string::npos) << message;
  EXPECT_NE(message.find("generate[0].colour"), std::string::npos) << message;
  message = LoadError(std::string(kMinimal) + "ground:\n  terrain: {amplitude_m: high}\n");
  EXPECT_NE(message.find("bad_world.yaml:4:"), std::string::npos) << message;
  EXPECT_NE(message.find("ground.terrain.amplitude_m"), std::string::npos) << message;
  message =
      LoadError(std::string(kMinimal) +
                "objects:\n  - {kind: road, points: [[0, 0], [9, 0]], curb_gaps_m: [[5, 2]]}\n");
  EXPECT_NE(message.find("objects[0].curb_gaps_m"), std::string::npos) << message;
  message = LoadError(std::string(kMinimal) +
                      "generate:\n  - {layout: row, object: {kind: road, points: [[0, 0], [1, 0]]},"
                      " from: [0, 0], to: [5, 0], spacing_m: 1}\n");
  EXPECT_NE(message.find("generate[0].object.kind"), std::string::npos) << message;
  message = LoadError("name: x\nroute: {points: [[0, 0], [5, 0], [1, 0]], corner_radius_m: 1}\n");
  EXPECT_NE(message.find("route.points"), std::string::npos) << message;
  EXPECT_NE(message.find("reverses"), std::string::npos) << message;
}

}  // namespace
}  // namespace vtrb::scenes
