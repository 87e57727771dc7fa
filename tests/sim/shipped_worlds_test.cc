// The shipped worlds in the simulator: every one loads without a warning, the heightfield is
// where the generator put it, and a route is driven on ground truth.
#include <gtest/gtest.h>

#include <cmath>

#include "scenes/world.h"
#include "sim/scene_lighting.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace vtrb::sim {
namespace {

using testing::TestDir;

/// A shipped world, generated with small textures (fast; layout and geometry are unchanged).
scenes::GeneratedWorld Generate(const std::string& name) {
  scenes::WorldDescription description =
      scenes::LoadWorldDescription(scenes::ResolveWorldFile(name));
  description.texture_size_px = 64;
  return scenes::GenerateWorld(description, TestDir() / name);
}

TEST(ShippedWorlds, EveryWorldLoadsWithoutWarnings) {
  const std::vector<std::string> names = scenes::ShippedWorldNames();
  ASSERT_GE(names.size(), 7u);
  for (const std::string& name : names) {
    World world(Generate(name), {});
    world.PlaceOnRoute(0.0, 0.5);
    world.StepFor(500'000'000);
    EXPECT_EQ(world.WarningCount(), 0) << name;
    // Standing on the route's start, upright, at the ground's height there.
    const Pose3 T = world.T_world_vehicle();
    EXPECT_GT(T.linear()(2, 2), 0.95) << name;
    const Eigen::Vector2d start = world.route().PointAt(0.0);
    EXPECT_NEAR((T.translation().head<2>() - start).norm(), 0.0, 0.1) << name;
    EXPECT_NEAR(T.translation().z(),
                world.GroundHeight(start.x(), start.y()) + world.config().grizzly.wheel_radius_m,
                0.05)
        << name;
  }
}

TEST(ShippedWorlds, HeightfieldMatchesTheGeneratorsTerrain) {
  const scenes::GeneratedWorld generated = Generate("offroad");
  ASSERT_TRUE(generated.terrain.has_value());
  World world(generated, {});
  // The simulator's ground (ray cast on the heightfield) against the generator's heights, along
  // the route and a metre to each side (clear of obstacles); the terrain is not symmetric, so a
  // flipped or transposed grid would show.
  double worst = 0.0;
  const scenes::Route& route = generated.route;
  for (double s = 0.0; s < route.Length(); s += 2.0) {
    const Eigen::Vector2d p = route.PointAt(s);
    const double h = route.HeadingAt(s);
    for (double side : {-1.0, 0.0, 1.0}) {
      const Eigen::Vector2d q = p + side * Eigen::Vector2d(-std::sin(h), std::cos(h));
      worst = std::max(
          worst, std::abs(world.GroundHeight(q.x(), q.y()) - generated.GroundHeight(q.x(), q.y())));
    }
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_GT(generated.terrain->max_height() - generated.terrain->min_height(), 1.0);
}

TEST(ShippedWorlds, CullingFarGeomsOutsideTheViewLeavesTheImageUnchanged) {
  // The campus from its east track at noon and in the low evening sun (long shadows): drawing
  // every geom and drawing only those near or in view give the same images, bar a few pixels.
  World world(Generate("campus"), {});
  world.PlaceOnRoute(120.0, 0.5);
  StereoRenderer culled(world, {});
  StereoRenderer everything(world, {.cull_beyond_m = 0.0});
  const SceneLighting lighting({});
  for (const char* when : {"2021-08-03 12:00", "2021-08-03 19:30"}) {
    const Lighting light = lighting.At(ParseLocalDateTime(when));
    const robot::StereoFrame a = culled.Render(world, light);
    const robot::StereoFrame b = everything.Render(world, light);
    int differing = 0;
    for (std::size_t i = 0; i < a.left.pixels.size(); ++i) {
      differing += std::abs(int(a.left.pixels[i]) - int(b.left.pixels[i])) > 2;
    }
    EXPECT_LT(differing, 0.002 * a.left.pixels.size()) << when;
  }
}

}  // namespace
}  // namespace vtrb::sim
