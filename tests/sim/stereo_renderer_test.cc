#include "sim/stereo_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "tests/sim/sim_test_util.h"

namespace vtrb::sim {
namespace {

using testing::FlatWorld;
using testing::TestDir;

/// Centroid (column, row) of the pure-red marker's pixels; count 0 if none.
struct Blob {
  double u = 0;
  double v = 0;
  int count = 0;
};
Blob FindRed(const robot::RgbImage& image) {
  Blob blob;
  for (int row = 0; row < image.height; ++row) {
    const std::uint8_t* p = image.Row(row);
    for (int col = 0; col < image.width; ++col, p += 3) {
      if (p[0] > 200 && p[1] < 60 && p[2] < 60) {
        blob.u += col;
        blob.v += row;
        ++blob.count;
      }
    }
  }
  if (blob.count > 0) {
    blob.u /= blob.count;
    blob.v /= blob.count;
  }
  return blob;
}

class StereoRendererTest : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("DISPLAY"); }
};

TEST_F(StereoRendererTest, RendersBothEyesWithoutADisplay) {
  World world(FlatWorld(TestDir()), {});
  world.PlaceVehicle(0, 0, 0);
  StereoRenderer renderer(world, {});
  const robot::StereoFrame frame = renderer.Render(world, Lighting{});
  EXPECT_EQ(frame.left.width, 512);
  EXPECT_EQ(frame.left.height, 384);
  EXPECT_EQ(frame.right.pixels.size(), 512u * 384u * 3u);
  // Top rows see the sky (blue-ish), bottom rows the grey ground: rows are top-down.
  const std::uint8_t* top = frame.left.Row(2) + 3 * 256;
  const std::uint8_t* bottom = frame.left.Row(380) + 3 * 256;
  EXPECT_GT(top[2], top[0] + 20) << "top row is not sky";
  EXPECT_LT(std::abs(bottom[2] - bottom[0]), 12) << "bottom row is not grey ground";
  EXPECT_NE(frame.left.pixels, frame.right.pixels);
}

TEST_F(StereoRendererTest, MarkerProjectsWhereTheRigPredicts) {
  // Small emissive red spheres at known places ahead of the vehicle.
  const std::vector<Eigen::Vector3d> markers = {{6.0, 0.5, 0.6}, {9.0, -1.5, 1.2}, {4.0, 1.0, 0.3}};
  for (const Eigen::Vector3d& marker : markers) {
    std::ostringstream body;
    body << "    <geom type=\"sphere\" size=\"0.06\" pos=\"" << marker.x() << " " << marker.y()
         << " " << marker.z() << "\" material=\"marker\" contype=\"0\" conaffinity=\"0\"/>\n";
    World world(FlatWorld(TestDir(), body.str()), {});
    world.PlaceVehicle(0, 0, 0);
    StereoRenderer renderer(world, {.depth = true});
    Lighting lighting;
    lighting.sun_casts_shadows = false;
    const robot::StereoFrame frame = renderer.Render(world, lighting);

    // Prediction from the ground-truth pose and the rig's calibration.
    const Eigen::Vector3d p_vehicle = world.T_world_vehicle().inverse() * marker;
    const auto left = world.rig().ProjectVehicle(p_vehicle);
    ASSERT_TRUE(left.has_value());
    const Eigen::Vector3d p_right = world.rig().T_vehicle_right().inverse() * p_vehicle;
    const double u_right = world.rig().cu() + world.rig().fu() * p_right.x() / p_right.z();

    const Blob seen_left = FindRed(frame.left);
    const Blob seen_right = FindRed(frame.right);
    ASSERT_GT(seen_left.count, 20);
    ASSERT_GT(seen_right.count, 20);
    EXPECT_NEAR(seen_left.u, left->u, 0.5);
    EXPECT_NEAR(seen_left.v, left->v, 0.5);
    EXPECT_NEAR(seen_right.u, u_right, 0.5);
    EXPECT_NEAR(seen_right.v, left->v, 0.5);
    EXPECT_NEAR(seen_left.u - seen_right.u, left->disparity, 0.5);

    // Ground-truth depth at the marker's centre: its near surface.
    const Eigen::Vector3d p_left = world.rig().T_vehicle_left().inverse() * p_vehicle;
    const int row = static_cast<int>(std::lround(seen_left.v));
    const int col = static_cast<int>(std::lround(seen_left.u));
    ASSERT_TRUE(frame.left_depth.has_value());
    EXPECT_NEAR(frame.left_depth->metres[row * 512 + col], p_left.z() - 0.06, 0.02);
  }
}

TEST_F(StereoRendererTest, SameInputsRenderIdenticalBytes) {
  auto render_once = [](const std::filesystem::path& dir) {
    const scenes::GeneratedWorld scene = FlatWorld(
        dir, "    <geom type=\"box\" size=\"1 1 1\" pos=\"8 2 1\" rgba=\"0.8 0.6 0.2 1\"/>\n");
    World world(scene, {});
    world.PlaceVehicle(0, 0, 0.2);
    world.SetTwist({0.5, 0.1});
    world.StepFor(500'000'000);
    StereoRenderer renderer(world, {});
    return renderer.Render(world, Lighting{});
  };
  const robot::StereoFrame a = render_once(TestDir() / "a");
  const robot::StereoFrame b = render_once(TestDir() / "b");
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_EQ(a.left.pixels, b.left.pixels);
  EXPECT_EQ(a.right.pixels, b.right.pixels);
}

TEST_F(StereoRendererTest, SunCastsShadowsThatMoveWithIt) {
  // A tall box beside the path: its shadow darkens different ground pixels as the sun moves.
  World world(FlatWorld(TestDir(),
                        "    <geom type=\"box\" size=\"0.3 0.3 3\" pos=\"7 -2 3\" "
                        "rgba=\"0.6 0.6 0.6 1\"/>\n"),
              {});
  world.PlaceVehicle(0, 0, 0);
  StereoRenderer renderer(world, {});
  auto mean_brightness = [](const robot::RgbImage& image) {
    double sum = 0;
    for (std::uint8_t p : image.pixels) sum += p;
    return sum / image.pixels.size();
  };
  Lighting lighting;
  lighting.to_sun_world =
      Eigen::Vector3d(0.0, -1.0, 1.0);  // from the right: shadow across the path
  const robot::StereoFrame shadowed = renderer.Render(world, lighting);
  lighting.sun_casts_shadows = false;
  const robot::StereoFrame unshadowed = renderer.Render(world, lighting);
  lighting.sun_casts_shadows = true;
  lighting.to_sun_world = Eigen::Vector3d(0.0, 1.0, 1.0);  // from the left: shadow away from view
  const robot::StereoFrame moved = renderer.Render(world, lighting);
  EXPECT_LT(mean_brightness(shadowed.left), mean_brightness(unshadowed.left) - 0.1);
  // The shadow's band on the ground, ~7 m ahead and to the left of the pole (rows ~155-170): the
  // sun's light is gone there, the sky's ambient stays.
  auto band_mean = [](const robot::RgbImage& image) {
    double sum = 0;
    for (int row = 150; row < 175; ++row) {
      for (int col = 20; col < 340; ++col) sum += image.Row(row)[3 * col + 1];
    }
    return sum / (25.0 * 320.0);
  };
  EXPECT_LT(band_mean(shadowed.left), band_mean(unshadowed.left) - 5.0);
  EXPECT_GT(band_mean(shadowed.left), 10.0) << "shadows keep the sky's ambient light";
  EXPECT_NE(shadowed.left.pixels, moved.left.pixels);
}

}  // namespace
}  // namespace vtrb::sim
