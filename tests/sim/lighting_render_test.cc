// Rendered lighting: night and headlights, fog, and the sun flare seen through the world.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "sim/camera_effects.h"
#include "sim/scene_lighting.h"
#include "sim/stereo_renderer.h"
#include "tests/sim/sim_test_util.h"

namespace vtrb::sim {
namespace {

using testing::FlatWorld;
using testing::TestDir;

LocalDateTime Toronto(int hour, int minute) { return {2021, 8, 3, hour, minute}; }

/// Mean of all channels over a rectangle of rows [row0, row1) and columns [col0, col1).
double MeanIn(const robot::RgbImage& image, int row0, int row1, int col0, int col1) {
  double sum = 0.0;
  for (int row = row0; row < row1; ++row) {
    for (int col = col0; col < col1; ++col) {
      const std::uint8_t* p = image.Row(row) + 3 * col;
      sum += p[0] + p[1] + p[2];
    }
  }
  return sum / (3.0 * (row1 - row0) * (col1 - col0));
}

class LightingRenderTest : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("DISPLAY"); }
};

TEST_F(LightingRenderTest, NightIsDarkExceptInTheHeadlightPool) {
  World world(FlatWorld(TestDir()), {});
  world.PlaceVehicle(0, 0, 0);
  StereoRenderer renderer(world, {});
  const SceneLighting lighting({});
  const robot::StereoFrame noon = renderer.Render(world, lighting.At(Toronto(12, 0)));
  const Lighting night_lighting = lighting.At(Toronto(3, 8));
  ASSERT_TRUE(night_lighting.headlights_on);
  const robot::StereoFrame night = renderer.Render(world, night_lighting);
  SceneLighting::Config off;
  off.headlights = HeadlightMode::kOff;
  const robot::StereoFrame dark = renderer.Render(world, SceneLighting(off).At(Toronto(3, 8)));

  // The horizon is at row ~55: rows 62-80 see the ground 25-60 m ahead, rows 300-380 about 2-4 m
  // ahead, the middle rows ~6-12 m ahead, inside the pool.
  const double noon_far = MeanIn(noon.left, 62, 80, 0, 512);
  const double night_far = MeanIn(night.left, 62, 80, 0, 512);
  const double noon_near = MeanIn(noon.left, 300, 380, 176, 336);
  const double night_near = MeanIn(night.left, 300, 380, 176, 336);
  const double night_mid = MeanIn(night.left, 120, 200, 176, 336);
  EXPECT_LT(night_far, 0.1 * noon_far) << "far ground at night";
  EXPECT_GT(night_near, 0.8 * noon_near) << "headlight pool";
  EXPECT_GT(night_mid, 0.3 * MeanIn(noon.left, 120, 200, 176, 336)) << "pool ~10 m ahead";
  EXPECT_LT(night_far, 0.2 * night_mid) << "the pool falls off with distance";
  // Headlights off: black, however near (the sky light keeps MuJoCo's grey ambient away).
  EXPECT_LT(MeanIn(dark.left, 200, 384, 0, 512), 4.0);
}

TEST_F(LightingRenderTest, FogLowersContrastWithDistance) {
  // White and black boxes side by side, near (8 m) and far (35 m).
  std::ostringstream body;
  for (const auto& [x, size] : {std::pair{8.0, 0.5}, std::pair{35.0, 2.0}}) {
    body << "    <geom type=\"box\" size=\"" << size << " " << size << " " << size << "\" pos=\""
         << x << " " << size << " " << size << "\" rgba=\"0.9 0.9 0.9 1\"/>\n"
         << "    <geom type=\"box\" size=\"" << size << " " << size << " " << size << "\" pos=\""
         << x << " " << -size << " " << size << "\" rgba=\"0.05 0.05 0.05 1\"/>\n";
  }
  World world(FlatWorld(TestDir(), body.str()), {});
  world.PlaceVehicle(0, 0, 0);
  StereoRenderer renderer(world, {});
  Lighting clear = SceneLighting({.fog_density_per_m = 0.0}).At(Toronto(12, 0));
  clear.sun_casts_shadows = false;
  Lighting foggy = clear;
  foggy.fog_density_per_m = 0.04;
  const robot::StereoFrame a = renderer.Render(world, clear);
  const robot::StereoFrame b = renderer.Render(world, foggy);

  // Contrast of each pair: the difference of the two boxes' front faces, sampled at their
  // projected centres.
  auto contrast = [&](const robot::StereoFrame& frame, double x, double size) {
    const Pose3 T_vehicle_world = world.T_world_vehicle().inverse();
    double value[2];
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d face(x - size, (k == 0 ? 1 : -1) * size, size);
      const auto pixel = world.rig().ProjectVehicle(T_vehicle_world * face);
      EXPECT_TRUE(pixel.has_value());
      const int u = static_cast<int>(std::lround(pixel->u));
      const int v = static_cast<int>(std::lround(pixel->v));
      value[k] = MeanIn(frame.left, v - 1, v + 2, u - 1, u + 2);
    }
    return value[0] - value[1];
  };
  const double near_clear = contrast(a, 8.0, 0.5);
  const double far_clear = contrast(a, 35.0, 2.0);
  ASSERT_GT(near_clear, 40.0);
  ASSERT_GT(far_clear, 40.0);
  // Exponential fog keeps exp(-density d) of the contrast at distance d (d from the camera, eye z).
  const double near_kept = contrast(b, 8.0, 0.5) / near_clear;
  const double far_kept = contrast(b, 35.0, 2.0) / far_clear;
  EXPECT_NEAR(near_kept, std::exp(-0.04 * 7.3), 0.08);
  EXPECT_NEAR(far_kept, std::exp(-0.04 * 32.8), 0.08);
  EXPECT_LT(far_kept, 0.5 * near_kept);

  // The painted sky fogs too: at the horizon it is the fog's colour.
  const std::uint8_t* horizon_sky = b.left.Row(50) + 3 * 20;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(horizon_sky[k], 255.0 * foggy.fog_rgb[k], 12.0) << k;
  }
}

TEST_F(LightingRenderTest, HeadlightsGlowInFog) {
  World world(FlatWorld(TestDir()), {});
  world.PlaceVehicle(0, 0, 0);
  StereoRenderer renderer(world, {});
  const Lighting clear = SceneLighting({.fog_density_per_m = 0.0}).At(Toronto(3, 8));
  ASSERT_TRUE(clear.headlights_on);
  Lighting foggy = clear;
  foggy.fog_density_per_m = 0.05;
  const robot::StereoFrame a = renderer.Render(world, clear);
  const robot::StereoFrame b = renderer.Render(world, foggy);
  // Above the horizon, inside the beams: black night sky without fog, lit fog with it.
  EXPECT_LT(MeanIn(a.left, 20, 50, 200, 312), 5.0);
  EXPECT_GT(MeanIn(b.left, 20, 50, 200, 312), 25.0);
}

TEST_F(LightingRenderTest, FlareSaturatesAroundTheVisibleSunOnly) {
  // A tall wall to the left of the view, for an occluded sun.
  World world(FlatWorld(TestDir(),
                        "    <geom type=\"box\" size=\"0.2 3 6\" pos=\"10 8 6\" "
                        "rgba=\"0.5 0.5 0.5 1\"/>\n"),
              {});
  world.PlaceVehicle(0, 0, 0);
  StereoRenderer renderer(world, {});
  CameraEffects::Config config;
  config.noise.enabled = false;

  // Renders with the sun towards `to_sun`; `sun_out` gets the left eye's sun. `no_flare` gets
  // the same frame with the effects applied as if there were no sun.
  auto render = [&](const Eigen::Vector3d& to_sun, SunInImage* sun_out,
                    robot::StereoFrame* no_flare = nullptr) {
    Lighting lighting = SceneLighting({}).At(Toronto(19, 57));
    lighting.to_sun_world = to_sun.normalized();
    robot::StereoFrame frame = renderer.Render(world, lighting);
    if (no_flare) {
      *no_flare = frame;
      CameraEffects(config).Apply({}, *no_flare);
    }
    const auto sun = LocateSunInEyes(world, lighting);
    *sun_out = sun[0];
    CameraEffects(config).Apply(sun, frame);
    return frame;
  };

  // Ahead, a little right and above the horizon: in view and unoccluded.
  SunInImage sun;
  const robot::StereoFrame flared = render({1.0, -0.25, 0.055}, &sun);
  ASSERT_TRUE(sun.visible);
  ASSERT_GT(sun.u, 10);
  ASSERT_LT(sun.u, 500);
  ASSERT_GT(sun.v, 10);
  ASSERT_LT(sun.v, 370);
  int saturated_near = 0;
  const int u = static_cast<int>(sun.u);
  const int v = static_cast<int>(sun.v);
  for (int row = v - 4; row <= v + 4; ++row) {
    for (int col = u - 4; col <= u + 4; ++col)
      saturated_near += flared.left.Row(row)[3 * col + 2] == 255;
  }
  EXPECT_EQ(saturated_near, 81);

  // Behind the camera: no flare (the same bytes as without a sun); the near ground has no
  // saturated pixel.
  SunInImage behind;
  robot::StereoFrame without_sun;
  const robot::StereoFrame plain = render({-1.0, 0.25, 0.055}, &behind, &without_sun);
  EXPECT_FALSE(behind.visible);
  EXPECT_GT(behind.off_axis_deg, 90.0);
  EXPECT_EQ(plain.left.pixels, without_sun.left.pixels);
  int saturated_ground = 0;
  for (int row = 250; row < 384; ++row) {
    for (int col = 0; col < 512; ++col) saturated_ground += plain.left.Row(row)[3 * col + 2] == 255;
  }
  EXPECT_EQ(saturated_ground, 0);

  // Behind the wall (ahead-left, low): in the field of view but hidden, so no flare either.
  SunInImage hidden;
  render({10.0, 8.0, 2.0}, &hidden);
  EXPECT_FALSE(hidden.visible);
  EXPECT_LT(hidden.off_axis_deg, 60.0);
}

TEST_F(LightingRenderTest, RenderAndEffectsAreDeterministic) {
  auto run = [](const std::filesystem::path& dir, std::uint64_t seed) {
    World world(FlatWorld(dir), {});
    world.PlaceVehicle(0, 0, 0.3);
    StereoRenderer renderer(world, {});
    const Lighting lighting = SceneLighting({}).At(Toronto(5, 0));
    CameraEffects::Config config;
    config.noise.seed = seed;
    CameraEffects effects(config);
    robot::StereoFrame frame = renderer.Render(world, lighting);
    effects.Apply(LocateSunInEyes(world, lighting), frame);
    return frame;
  };
  const robot::StereoFrame a = run(TestDir() / "a", 7);
  const robot::StereoFrame b = run(TestDir() / "b", 7);
  const robot::StereoFrame c = run(TestDir() / "c", 8);
  EXPECT_EQ(a.left.pixels, b.left.pixels);
  EXPECT_EQ(a.right.pixels, b.right.pixels);
  EXPECT_NE(a.left.pixels, c.left.pixels);
}

}  // namespace
}  // namespace vtrb::sim
