#include "sim/hdr_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "sim/sky.h"
#include "sim/stereo_camera.h"
#include "tests/sim/sim_test_util.h"

namespace vtrb::sim {
namespace {

using testing::FlatWorld;
using testing::TestDir;

constexpr double kDeg = std::numbers::pi / 180.0;

/// Direction towards a sun at `elevation_deg` above the horizon and `azimuth_deg`
/// counter-clockwise from +x (east).
Eigen::Vector3d ToSun(double elevation_deg, double azimuth_deg) {
  return {std::cos(elevation_deg * kDeg) * std::cos(azimuth_deg * kDeg),
          std::cos(elevation_deg * kDeg) * std::sin(azimuth_deg * kDeg),
          std::sin(elevation_deg * kDeg)};
}

Lighting SunLighting(const Eigen::Vector3d& to_sun) {
  Lighting lighting;
  lighting.to_sun_world = to_sun;
  return lighting;
}

/// Night: the sun far below the horizon, headlights on.
Lighting HeadlightLighting() {
  Lighting lighting;
  lighting.to_sun_world = ToSun(-40.0, 90.0);
  lighting.headlights_on = true;
  return lighting;
}

double Luminance(const RadianceImage& image, int col, int row) {
  const float* p = image.Row(row) + 3 * col;
  return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

/// Mean luminance over a square of (2 r + 1)^2 pixels.
double MeanLuminance(const RadianceImage& image, int col, int row, int r = 1) {
  double sum = 0.0;
  for (int dr = -r; dr <= r; ++dr)
    for (int dc = -r; dc <= r; ++dc) sum += Luminance(image, col + dc, row + dr);
  return sum / ((2 * r + 1) * (2 * r + 1));
}

/// A flat world whose plain materials reflect diffusely only (no specular lobe), with `body`.
scenes::GeneratedWorld MatteWorld(const std::filesystem::path& dir, const std::string& body) {
  scenes::GeneratedWorld world = FlatWorld(dir, body);
  world.assets_xml = R"(    <material name="grey" rgba="0.5 0.5 0.5 1" specular="0"/>
    <material name="marker" rgba="1 0 0 1" specular="0"/>
)";
  return world;
}

class HdrRendererTest : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("DISPLAY"); }
};

TEST_F(HdrRendererTest, MarkersProjectWhereTheRigPredicts) {
  // Red spheres at known places ahead of the vehicle, lit by a high sun.
  const std::vector<Eigen::Vector3d> markers = {{6.0, 0.5, 0.6}, {9.0, -1.5, 1.2}, {4.0, 1.0, 0.3}};
  for (const Eigen::Vector3d& marker : markers) {
    std::ostringstream body;
    body << "    <geom type=\"sphere\" size=\"0.06\" pos=\"" << marker.x() << " " << marker.y()
         << " " << marker.z() << "\" material=\"marker\" contype=\"0\" conaffinity=\"0\"/>\n";
    World world(MatteWorld(TestDir(), body.str()), {});
    world.PlaceVehicle(0, 0, 0);
    HdrRenderer renderer(world, {.depth = true});
    const RadianceFrame frame = renderer.Render(world, SunLighting(ToSun(70, 200)));

    // Red pixels: red well above green and blue.
    const auto find = [](const RadianceImage& image) {
      double u = 0, v = 0;
      int n = 0;
      for (int row = 0; row < image.height; ++row) {
        for (int col = 0; col < image.width; ++col) {
          const float* p = image.Row(row) + 3 * col;
          if (p[0] > 4.0f * std::max(p[1], p[2]) && p[0] > 100.0f) {
            u += col;
            v += row;
            ++n;
          }
        }
      }
      return std::array<double, 3>{n > 0 ? u / n : -1, n > 0 ? v / n : -1, double(n)};
    };
    const auto left = find(frame.left);
    const auto right = find(frame.right);
    ASSERT_GT(left[2], 4) << "marker not seen in the left eye";
    ASSERT_GT(right[2], 4) << "marker not seen in the right eye";

    // The rig's prediction from the ground-truth pose.
    const Eigen::Vector3d p_vehicle = world.T_world_vehicle().inverse() * marker;
    const auto predicted_left = world.rig().ProjectVehicle(p_vehicle);
    ASSERT_TRUE(predicted_left.has_value());
    EXPECT_NEAR(left[0], predicted_left->u, 0.5) << "marker " << marker.transpose();
    EXPECT_NEAR(left[1], predicted_left->v, 0.5) << "marker " << marker.transpose();
    EXPECT_NEAR(left[0] - right[0], predicted_left->disparity, 0.5)
        << "disparity of marker " << marker.transpose();

    // Depth along the optical axis at the marker's centre: its front surface.
    const Eigen::Vector3d p_left = world.rig().T_vehicle_left().inverse() * p_vehicle;
    ASSERT_TRUE(frame.left_depth.has_value());
    const int col = static_cast<int>(std::lround(predicted_left->u));
    const int row = static_cast<int>(std::lround(predicted_left->v));
    const float depth = frame.left_depth->metres[static_cast<std::size_t>(row) * 512 + col];
    const double front = p_left.z() - 0.06 * p_left.z() / p_left.norm();
    EXPECT_NEAR(depth, front, 0.01) << "marker " << marker.transpose();
  }
}

/// Luminance of the left image's pixels that see the ground plane (z = 0) more than 1.5 m away.
std::vector<double> GroundLuminance(const RadianceFrame& frame, const World& world) {
  const Pose3 T_world_left = world.T_world_vehicle() * world.rig().T_vehicle_left();
  std::vector<double> values;
  for (int row = 0; row < frame.left.height; ++row) {
    for (int col = 0; col < frame.left.width; ++col) {
      const float z = frame.left_depth->metres[static_cast<std::size_t>(row) * 512 + col];
      if (!std::isfinite(z) || z < 1.5f) continue;
      const Eigen::Vector3d ray((col - world.rig().cu()) / world.rig().fu(),
                                (row - world.rig().cv()) / world.rig().fv(), 1.0);
      if (std::abs((T_world_left * (z * ray)).z()) > 0.01) continue;
      values.push_back(Luminance(frame.left, col, row));
    }
  }
  return values;
}

TEST_F(HdrRendererTest, SunFollowsLambertsCosineLaw) {
  // A grey plane, partly shaded by a floating slab: lit minus shaded is the sun's share, which
  // must be albedo / pi * E_sun * sin(elevation) (the sky's light reaches both alike).
  const std::string slab =
      "    <geom type=\"box\" size=\"1.5 1.5 0.05\" pos=\"6 0 2\" material=\"grey\" "
      "contype=\"0\" conaffinity=\"0\"/>\n";
  World world(MatteWorld(TestDir(), slab), {});
  world.PlaceVehicle(0, 0, 0);
  HdrRenderer renderer(world, {.depth = true});
  const double albedo = std::pow((0.5 + 0.055) / 1.055, 2.4);  // sRGB 0.5, linear
  for (const double elevation : {70.0, 45.0, 25.0}) {
    const Eigen::Vector3d to_sun = ToSun(elevation, 180.0);
    const RadianceFrame frame = renderer.Render(world, SunLighting(to_sun));
    // The ground is uniform where lit and uniform where shaded.
    const std::vector<double> ground = GroundLuminance(frame, world);
    ASSERT_GT(ground.size(), 1000u);
    const double lit = *std::max_element(ground.begin(), ground.end());
    const double shaded = *std::min_element(ground.begin(), ground.end());
    const Eigen::Vector3f sun = Sky(to_sun, {}).SunIlluminance();
    const double sun_y = 0.2126 * sun.x() + 0.7152 * sun.y() + 0.0722 * sun.z();
    const double expected = albedo / std::numbers::pi * sun_y * std::sin(elevation * kDeg);
    EXPECT_NEAR((lit - shaded) / expected, 1.0, 0.02) << "sun at " << elevation << " deg";
  }
}

/// Irradiance the test expects from the two headlights on a wall facing them at `distance_m`
/// ahead of the lamps, at the point straight ahead of the vehicle at lamp height (the model of
/// the shader: I0 cos^exponent of the off-axis angle over distance squared, times the cosine of
/// incidence).
double ExpectedHeadlightIrradiance(const robot::HeadlightConfig& h, double intensity_cd,
                                   double distance_m) {
  double e = 0.0;
  for (const double side : {-0.5, 0.5}) {
    const double lateral = side * h.spacing_m;
    const double r2 = distance_m * distance_m + lateral * lateral;
    const double cos_axis = distance_m / std::sqrt(r2);
    e += intensity_cd * std::pow(cos_axis, h.exponent) / r2 * cos_axis;
  }
  return e;
}

TEST_F(HdrRendererTest, HeadlightIrradianceFallsAsInverseSquare) {
  World::Config config;
  config.grizzly.headlight.tilt_down_deg = 0.0;  // the axis level, straight at the wall
  const robot::HeadlightConfig& h = config.grizzly.headlight;
  std::vector<double> measured;
  std::vector<double> expected;
  for (const double distance : {4.0, 8.0}) {
    // A wide wall facing the vehicle, `distance` ahead of the lamps.
    const double x = h.forward_m + distance;
    std::ostringstream wall;
    wall << "    <geom type=\"box\" size=\"0.05 6 3\" pos=\"" << x + 0.05
         << " 0 2\" material=\"grey\" contype=\"0\" conaffinity=\"0\"/>\n";
    World world(MatteWorld(TestDir(), wall.str()), config);
    world.PlaceVehicle(0, 0, 0);
    HdrRenderer renderer(world, {});
    const RadianceFrame on = renderer.Render(world, HeadlightLighting());
    Lighting dark = HeadlightLighting();
    dark.headlights_on = false;
    const RadianceFrame off = renderer.Render(world, dark);

    // The wall's point straight ahead at lamp height, in the left image.
    const Pose3 T = world.T_world_vehicle();
    const double lamp_z = (T * Eigen::Vector3d(h.forward_m, 0, h.height_m)).z();
    const Eigen::Vector3d point(x, 0.0, lamp_z);
    const auto pixel = world.rig().ProjectVehicle(T.inverse() * point);
    ASSERT_TRUE(pixel.has_value());
    const int col = static_cast<int>(std::lround(pixel->u));
    const int row = static_cast<int>(std::lround(pixel->v));
    const double radiance = MeanLuminance(on.left, col, row) - MeanLuminance(off.left, col, row);
    const double albedo = std::pow((0.5 + 0.055) / 1.055, 2.4);
    measured.push_back(radiance * std::numbers::pi / albedo);
    expected.push_back(
        ExpectedHeadlightIrradiance(h, HdrRenderer::Config{}.headlight_intensity_cd, distance));
  }
  // The ratio between the distances, and each value, within 5%.
  EXPECT_NEAR((measured[0] / measured[1]) / (expected[0] / expected[1]), 1.0, 0.05);
  EXPECT_NEAR(measured[0] / expected[0], 1.0, 0.05);
  EXPECT_NEAR(measured[1] / expected[1], 1.0, 0.05);
}

TEST_F(HdrRendererTest, HeadlightPoolShowsOnABoxFace) {
  // One box, its front face a single quad 5 m ahead: the pool peaks inside the face, which
  // lighting at the corners alone could not give.
  const std::string box =
      "    <geom type=\"box\" size=\"0.3 1.5 1.0\" pos=\"6.2 0 1.0\" material=\"grey\" "
      "contype=\"0\" conaffinity=\"0\"/>\n";
  World world(MatteWorld(TestDir(), box), {});
  world.PlaceVehicle(0, 0, 0);
  HdrRenderer renderer(world, {.depth = true});
  const RadianceFrame on = renderer.Render(world, HeadlightLighting());
  Lighting dark = HeadlightLighting();
  dark.headlights_on = false;
  const RadianceFrame off = renderer.Render(world, dark);

  // The face's pixels: depth within 5 cm of the face's plane.
  const Pose3 T_world_left = world.T_world_vehicle() * world.rig().T_vehicle_left();
  double brightest = 0.0, darkest = 1e30, dark_max = 0.0;
  int best_col = -1, best_row = -1, min_col = 512, max_col = -1, min_row = 384, max_row = -1;
  for (int row = 0; row < 384; ++row) {
    for (int col = 0; col < 512; ++col) {
      const float z = on.left_depth->metres[static_cast<std::size_t>(row) * 512 + col];
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d ray((col - world.rig().cu()) / world.rig().fu(),
                                (row - world.rig().cv()) / world.rig().fv(), 1.0);
      const Eigen::Vector3d p = T_world_left * (z * ray);
      if (std::abs(p.x() - 5.9) > 0.05) continue;
      min_col = std::min(min_col, col), max_col = std::max(max_col, col);
      min_row = std::min(min_row, row), max_row = std::max(max_row, row);
      const double l = Luminance(on.left, col, row);
      dark_max = std::max(dark_max, Luminance(off.left, col, row));
      if (l > brightest) brightest = l, best_col = col, best_row = row;
      darkest = std::min(darkest, l);
    }
  }
  ASSERT_GT(max_col - min_col, 50) << "the box face is not in view";
  EXPECT_GT(brightest, 50.0 * dark_max) << "no pool of headlight on the face";
  EXPECT_GT(brightest, 1.5 * darkest) << "the face is lit evenly";
  EXPECT_GT(best_col, min_col + 5);
  EXPECT_LT(best_col, max_col - 5);
  EXPECT_GT(best_row, min_row + 5);
  EXPECT_LT(best_row, max_row - 5);
}

TEST_F(HdrRendererTest, PoleShadowTipLiesWhereTheSunPutsIt) {
  // A 3 m pole of radius 0.1 m at (8, 2); the sun at 45 deg casts its shadow forward and right.
  const Eigen::Vector2d base(8.0, 2.0);
  const double height = 3.0;
  const double radius = 0.1;
  std::ostringstream pole;
  pole << "    <geom type=\"cylinder\" size=\"" << radius << " " << 0.5 * height << "\" pos=\""
       << base.x() << " " << base.y() << " " << 0.5 * height
       << "\" material=\"grey\" contype=\"0\" conaffinity=\"0\"/>\n";
  World world(MatteWorld(TestDir(), pole.str()), {});
  world.PlaceVehicle(0, 0, 0);
  HdrRenderer renderer(world, {});
  const Eigen::Vector2d shadow_dir = Eigen::Vector2d(1.0, -0.6).normalized();
  const double elevation = 45.0;
  const double azimuth = std::atan2(-shadow_dir.y(), -shadow_dir.x()) / kDeg;
  const RadianceFrame frame = renderer.Render(world, SunLighting(ToSun(elevation, azimuth)));

  // Expected tip: the far edge of the top disc's shadow on the ground.
  const double length = height / std::tan(elevation * kDeg) + radius;
  const Eigen::Vector2d tip = base + length * shadow_dir;
  const Pose3 T_vehicle_world = world.T_world_vehicle().inverse();
  const auto project = [&](const Eigen::Vector2d& p) {
    const auto pixel =
        *world.rig().ProjectVehicle(T_vehicle_world * Eigen::Vector3d(p.x(), p.y(), 0.0));
    return Eigen::Vector2d(pixel.u, pixel.v);
  };
  const Eigen::Vector2d tip_px = project(tip);

  // Walk the image along the shadow's centre line, from its middle past the tip, and find where
  // the ground turns from shaded to lit (half-way between the two levels).
  const Eigen::Vector2d from = project(base + 0.5 * length * shadow_dir);
  const Eigen::Vector2d to = project(base + (length + 1.5) * shadow_dir);
  const auto sample = [&](const Eigen::Vector2d& px) {
    const int c = static_cast<int>(std::floor(px.x()));
    const int r = static_cast<int>(std::floor(px.y()));
    const double fx = px.x() - c, fy = px.y() - r;
    return (1 - fy) *
               ((1 - fx) * Luminance(frame.left, c, r) + fx * Luminance(frame.left, c + 1, r)) +
           fy * ((1 - fx) * Luminance(frame.left, c, r + 1) +
                 fx * Luminance(frame.left, c + 1, r + 1));
  };
  const double shaded = sample(from);
  const double lit = sample(to);
  ASSERT_GT(lit, 2.0 * shaded) << "no shadow along the line";
  const double half = 0.5 * (shaded + lit);
  Eigen::Vector2d edge = to;
  const int steps = 2000;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d px = from + (to - from) * (double(i) / steps);
    if (sample(px) >= half) {
      edge = px;
      break;
    }
  }
  EXPECT_LT((edge - tip_px).norm(), 2.0)
      << "edge at " << edge.transpose() << ", expected " << tip_px.transpose();
}

/// Zero-mean normalized cross-correlation of two images' luminance over a region.
double Zncc(const RadianceImage& a, const RadianceImage& b, int col0, int row0, int cols,
            int rows) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const double n = double(cols) * rows;
  for (int row = row0; row < row0 + rows; ++row) {
    for (int col = col0; col < col0 + cols; ++col) {
      const double x = Luminance(a, col, row);
      const double y = Luminance(b, col, row);
      sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
    }
  }
  const double cov = sab / n - (sa / n) * (sb / n);
  const double va = saa / n - (sa / n) * (sa / n);
  const double vb = sbb / n - (sb / n) * (sb / n);
  return cov / std::sqrt(va * vb);
}

/// The same ZNCC on 8-bit images (MuJoCo's renderer), on the mean of the channels.
double Zncc(const robot::RgbImage& a, const robot::RgbImage& b, int col0, int row0, int cols,
            int rows) {
  RadianceImage fa(a.width, a.height), fb(b.width, b.height);
  for (std::size_t i = 0; i < a.pixels.size(); ++i) fa.rgb[i] = a.pixels[i];
  for (std::size_t i = 0; i < b.pixels.size(); ++i) fb.rgb[i] = b.pixels[i];
  return Zncc(fa, fb, col0, row0, cols, rows);
}

TEST_F(HdrRendererTest, GravelReliefChangesWithTheLight) {
  // A gravel ground (the shipped texture and its relief), no track.
  scenes::WorldDescription description;
  description.name = "gravel";
  description.ground_texture = scenes::TextureKind::kGravel;
  description.ground_tile_m = 2.0;
  description.route.points = {{0, 0}, {50, 0}};
  description.route.surface = std::nullopt;
  const std::filesystem::path dir = TestDir();
  const scenes::GeneratedWorld generated = scenes::GenerateWorld(description, dir / "world");
  World world(generated, {});
  world.PlaceVehicle(0, 0, 0);

  // A patch of ground 2 to 4 m ahead, lit three ways, and one sun at two strengths (haze).
  const Eigen::Vector3d high = ToSun(60.0, 200.0);
  const Eigen::Vector3d low_side = ToSun(10.0, 90.0);  // from the vehicle's left
  HdrRenderer renderer(world, {});
  const RadianceFrame sun60 = renderer.Render(world, SunLighting(high));
  const RadianceFrame sun10 = renderer.Render(world, SunLighting(low_side));
  const RadianceFrame headlights = renderer.Render(world, HeadlightLighting());
  HdrRenderer::Config hazy;
  hazy.sky.turbidity = 6.0;
  HdrRenderer hazy_renderer(world, hazy);
  const RadianceFrame sun60_hazy = hazy_renderer.Render(world, SunLighting(high));
  const int col0 = 176, row0 = 290, cols = 160, rows = 80;
  const double sun_vs_headlights = Zncc(sun60.left, headlights.left, col0, row0, cols, rows);
  const double sun_vs_low_sun = Zncc(sun60.left, sun10.left, col0, row0, cols, rows);
  const double two_strengths = Zncc(sun60.left, sun60_hazy.left, col0, row0, cols, rows);

  // MuJoCo's renderer on the same patch, for comparison (recorded, not bounded).
  StereoRenderer mujoco(world, {});
  Lighting mj60 = SunLighting(high), mj10 = SunLighting(low_side);
  const robot::StereoFrame m60 = mujoco.Render(world, mj60);
  const robot::StereoFrame m10 = mujoco.Render(world, mj10);
  const robot::StereoFrame mhead = mujoco.Render(world, HeadlightLighting());
  RecordProperty("hdr_sun60_vs_headlights", std::to_string(sun_vs_headlights));
  RecordProperty("hdr_sun60_vs_sun10", std::to_string(sun_vs_low_sun));
  RecordProperty("hdr_sun60_two_strengths", std::to_string(two_strengths));
  RecordProperty("mujoco_sun60_vs_headlights",
                 std::to_string(Zncc(m60.left, mhead.left, col0, row0, cols, rows)));
  RecordProperty("mujoco_sun60_vs_sun10",
                 std::to_string(Zncc(m60.left, m10.left, col0, row0, cols, rows)));
  std::cout << "ZNCC hdr: 60 vs headlights " << sun_vs_headlights << ", 60 vs 10 " << sun_vs_low_sun
            << ", two strengths " << two_strengths << "; mujoco: 60 vs headlights "
            << Zncc(m60.left, mhead.left, col0, row0, cols, rows) << ", 60 vs 10 "
            << Zncc(m60.left, m10.left, col0, row0, cols, rows) << "\n";

  // The 60 deg sun against the headlights, the sun at four azimuths a quarter turn apart (the
  // day's sun comes from all sides). Behind the camera (200 deg) it lights the stones' faces the
  // headlights light, so there the patches agree most (the shading alone, on a white albedo,
  // correlates at 0.74); ahead and from the sides the faces differ. The headlights' fall-off over
  // the patch alone gives 0.83 on flat ground; a relief 0.5 to 3 times as deep gives 0.76 to 0.73
  // behind the camera, four times the pixels 0.73.
  double sum = 0.0;
  for (const double azimuth : {20.0, 110.0, 200.0, 290.0}) {
    const RadianceFrame sun = renderer.Render(world, SunLighting(ToSun(60.0, azimuth)));
    const double zncc = Zncc(sun.left, headlights.left, col0, row0, cols, rows);
    RecordProperty("hdr_sun60_az" + std::to_string(int(azimuth)) + "_vs_headlights",
                   std::to_string(zncc));
    const robot::StereoFrame m = mujoco.Render(world, SunLighting(ToSun(60.0, azimuth)));
    const double mujoco_zncc = Zncc(m.left, mhead.left, col0, row0, cols, rows);
    RecordProperty("mujoco_sun60_az" + std::to_string(int(azimuth)) + "_vs_headlights",
                   std::to_string(mujoco_zncc));
    std::cout << "ZNCC, 60 deg sun at azimuth " << azimuth << " vs headlights: hdr " << zncc
              << ", mujoco " << mujoco_zncc << "\n";
    EXPECT_LT(zncc, 0.8) << azimuth;
    sum += zncc;
  }
  // Measured: over the four azimuths 0.32, 0.60, 0.73, 0.46 (mean 0.53; MuJoCo's renderer 0.93 at
  // each); 60 vs 10 deg 0.70 (MuJoCo's 0.9998); two strengths 0.999.
  EXPECT_LT(sum / 4.0, 0.6);
  EXPECT_LT(sun_vs_headlights, 0.8);
  EXPECT_LT(sun_vs_low_sun, 0.8);
  EXPECT_GT(two_strengths, 0.95);
}

TEST_F(HdrRendererTest, RerunsGiveIdenticalBytes) {
  scenes::WorldDescription description;
  description.name = "gravel";
  description.ground_texture = scenes::TextureKind::kGravel;
  description.route.points = {{0, 0}, {50, 0}};
  const scenes::GeneratedWorld generated = scenes::GenerateWorld(description, TestDir() / "world");
  World world(generated, {});
  world.PlaceVehicle(0, 0, 0);
  const Lighting lighting = SunLighting(ToSun(30.0, 120.0));
  HdrRenderer a(world, {});
  HdrRenderer b(world, {});
  const RadianceFrame first = a.Render(world, lighting);
  const RadianceFrame again = a.Render(world, lighting);
  const RadianceFrame other = b.Render(world, lighting);
  EXPECT_EQ(first.left.rgb, again.left.rgb);
  EXPECT_EQ(first.right.rgb, other.right.rgb);

  // Through the camera, seeded: the same bytes twice, other bytes with another seed.
  StereoCamera camera_a(world, {.renderer = RendererKind::kHdr, .noise_seed = 5});
  StereoCamera camera_b(world, {.renderer = RendererKind::kHdr, .noise_seed = 5});
  StereoCamera camera_c(world, {.renderer = RendererKind::kHdr, .noise_seed = 6});
  const robot::StereoFrame fa = camera_a.Capture(world, lighting);
  const robot::StereoFrame fb = camera_b.Capture(world, lighting);
  const robot::StereoFrame fc = camera_c.Capture(world, lighting);
  EXPECT_EQ(fa.left.pixels, fb.left.pixels);
  EXPECT_EQ(fa.right.pixels, fb.right.pixels);
  EXPECT_NE(fa.left.pixels, fc.left.pixels);
}

}  // namespace
}  // namespace vtrb::sim
