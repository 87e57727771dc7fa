#include "sim/camera_effects.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/util/input_error.h"

namespace vtrb::sim {
namespace {

constexpr int kWidth = 128;
constexpr int kHeight = 96;

/// A stereo frame of one flat grey level in both eyes.
robot::StereoFrame FlatFrame(std::uint8_t level, std::int64_t t_ns = 0) {
  robot::StereoFrame frame;
  frame.t_ns = t_ns;
  frame.left = robot::RgbImage(kWidth, kHeight);
  frame.right = robot::RgbImage(kWidth, kHeight);
  std::fill(frame.left.pixels.begin(), frame.left.pixels.end(), level);
  std::fill(frame.right.pixels.begin(), frame.right.pixels.end(), level);
  return frame;
}

/// A frame with a diagonal gradient, different in each eye.
robot::StereoFrame GradientFrame() {
  robot::StereoFrame frame = FlatFrame(0);
  for (std::size_t i = 0; i < frame.left.pixels.size(); ++i) {
    frame.left.pixels[i] = static_cast<std::uint8_t>((i / 3 + i % 3 * 40) % 256);
    frame.right.pixels[i] = static_cast<std::uint8_t>((i / 5 + 17) % 256);
  }
  return frame;
}

CameraEffects::Config NoFlare() {
  CameraEffects::Config config;
  config.flare.enabled = false;
  return config;
}

struct Stats {
  double mean = 0.0;
  double stddev = 0.0;
};
/// Mean and standard deviation of a - b over all bytes of both eyes.
Stats Difference(const robot::StereoFrame& a, const robot::StereoFrame& b) {
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t n = 0;
  for (const auto& [x, y] : {std::pair{&a.left, &b.left}, std::pair{&a.right, &b.right}}) {
    for (std::size_t i = 0; i < x->pixels.size(); ++i) {
      const double d = static_cast<double>(x->pixels[i]) - y->pixels[i];
      sum += d;
      sum2 += d * d;
      ++n;
    }
  }
  const double mean = sum / n;
  return {mean, std::sqrt(sum2 / n - mean * mean)};
}

TEST(CameraEffects, SameSeedsGiveIdenticalBytes) {
  CameraEffects a(NoFlare());
  CameraEffects b(NoFlare());
  robot::StereoFrame fa = GradientFrame();
  robot::StereoFrame fb = GradientFrame();
  a.Apply({}, fa);
  b.Apply({}, fb);
  EXPECT_EQ(fa.left.pixels, fb.left.pixels);
  EXPECT_EQ(fa.right.pixels, fb.right.pixels);
  // Reset restarts the streams: the same frame again gives the same bytes.
  a.Reset();
  robot::StereoFrame again = GradientFrame();
  a.Apply({}, again);
  EXPECT_EQ(again.left.pixels, fa.left.pixels);
}

TEST(CameraEffects, NoiseSeedChangesOnlyTheNoise) {
  // Noiseless: the seed has no effect at all.
  CameraEffects::Config quiet = NoFlare();
  quiet.noise.enabled = false;
  quiet.exposure.enabled = false;
  CameraEffects::Config quiet_other = quiet;
  quiet_other.noise.seed = 99;
  robot::StereoFrame clean = FlatFrame(100);
  robot::StereoFrame clean_other = FlatFrame(100);
  CameraEffects(quiet).Apply({}, clean);
  CameraEffects(quiet_other).Apply({}, clean_other);
  EXPECT_EQ(clean.left.pixels, clean_other.left.pixels);
  EXPECT_EQ(clean.left.pixels, FlatFrame(100).left.pixels) << "unit gain, no noise: unchanged";

  // Noisy, two seeds: both differ from the clean frame by zero-mean noise of the model's size,
  // and from each other; the exposure does not depend on the noise.
  CameraEffects::Config noisy = quiet;
  noisy.noise.enabled = true;
  noisy.noise.seed = 1;
  CameraEffects::Config noisy_other = noisy;
  noisy_other.noise.seed = 2;
  CameraEffects first(noisy);
  CameraEffects second(noisy_other);
  robot::StereoFrame a = FlatFrame(100);
  robot::StereoFrame b = FlatFrame(100);
  first.Apply({}, a);
  second.Apply({}, b);
  EXPECT_EQ(first.gain(), second.gain());
  EXPECT_NE(a.left.pixels, b.left.pixels);

  // The model's noise at unit gain for a level v (full scale 1), in 8-bit counts.
  const CameraEffects::Noise& n = noisy.noise;
  const double v = 100.0 / 255.0;
  const double expected_dn =
      255.0 * std::sqrt(v / n.full_well_e + std::pow(n.read_noise_e / n.full_well_e, 2) +
                        std::pow(n.adc_noise_dn / 255.0, 2));
  // Quantisation to whole counts adds 1/12 count^2.
  const double expected = std::sqrt(expected_dn * expected_dn + 1.0 / 12.0);
  for (const robot::StereoFrame* noisy_frame : {&a, &b}) {
    const Stats s = Difference(*noisy_frame, clean);
    EXPECT_NEAR(s.mean, 0.0, 0.05);
    EXPECT_NEAR(s.stddev, expected, 0.08 * expected);
  }
  // Independent streams: the difference of two noisy frames has sqrt(2) times the noise.
  EXPECT_NEAR(Difference(a, b).stddev, std::sqrt(2.0) * expected, 0.1 * expected);
}

TEST(CameraEffects, NoiseGrowsWithGain) {
  CameraEffects::Config config = NoFlare();
  CameraEffects::Config quiet = config;
  quiet.noise.enabled = false;

  // A dark frame needs more gain than a bright one; after the gain, it is noisier.
  auto noise_at = [&](std::uint8_t level, double* gain) {
    CameraEffects noisy(config);
    CameraEffects clean(quiet);
    robot::StereoFrame a = FlatFrame(level);
    robot::StereoFrame b = FlatFrame(level);
    noisy.Apply({}, a);
    clean.Apply({}, b);
    *gain = noisy.gain();
    return Difference(a, b).stddev;
  };
  double dark_gain = 0.0;
  double bright_gain = 0.0;
  const double dark_noise = noise_at(5, &dark_gain);
  const double bright_noise = noise_at(107, &bright_gain);
  EXPECT_NEAR(dark_gain, config.exposure.max_gain, 1e-9);  // 0.42 / (5 / 255) > 16
  EXPECT_NEAR(bright_gain, config.exposure.target / (107.0 / 255.0), 1e-3);
  EXPECT_GT(dark_noise, 2.0 * bright_noise);
}

TEST(CameraEffects, ExposureFollowsWithTheTimeConstantInSimulatedTime) {
  CameraEffects::Config config = NoFlare();
  config.noise.enabled = false;
  CameraEffects effects(config);
  const CameraEffects::Exposure& x = config.exposure;

  // First frame: straight to the target gain.
  robot::StereoFrame bright = FlatFrame(200, 0);
  effects.Apply({}, bright);
  const double g0 = x.target / (200.0 / 255.0);
  EXPECT_NEAR(effects.gain(), g0, 1e-6);
  EXPECT_NEAR(bright.left.pixels[0], std::lround(200 * g0), 1.0);

  // 100 ms later the scene is dark: the gain moves part of the way, in log space.
  robot::StereoFrame dark = FlatFrame(40, 100'000'000);
  effects.Apply({}, dark);
  const double g_wanted = x.target / (40.0 / 255.0);
  const double alpha = 1.0 - std::exp(-0.1 / x.time_constant_s);
  EXPECT_NEAR(effects.gain(), std::exp(std::log(g0) + alpha * (std::log(g_wanted) - std::log(g0))),
              1e-6);

  // Long after, it has arrived.
  for (int i = 2; i < 60; ++i) {
    robot::StereoFrame frame = FlatFrame(40, i * 100'000'000LL);
    effects.Apply({}, frame);
  }
  EXPECT_NEAR(effects.gain(), g_wanted, 1e-4);
}

TEST(CameraEffects, SaturatesAtFullScale) {
  CameraEffects::Config config = NoFlare();
  config.noise.enabled = false;
  config.exposure.min_gain = 2.0;
  config.exposure.max_gain = 2.0;
  robot::StereoFrame frame = GradientFrame();
  const robot::StereoFrame original = frame;
  CameraEffects(config).Apply({}, frame);
  for (std::size_t i = 0; i < frame.left.pixels.size(); ++i) {
    const int expected = std::min(255, 2 * original.left.pixels[i]);
    ASSERT_NEAR(frame.left.pixels[i], expected, 1) << i;
  }
}

TEST(CameraEffects, FlareSaturatesAroundTheSunAndFadesOffAxis) {
  CameraEffects::Config config;
  config.noise.enabled = false;
  config.exposure.enabled = false;
  auto with_sun = [&](const SunInImage& sun) {
    robot::StereoFrame frame = FlatFrame(60);
    CameraEffects(config).Apply({sun, sun}, frame);
    return frame;
  };
  const SunInImage near_axis{.visible = true, .u = 90, .v = 20, .off_axis_deg = 10, .intensity = 1};
  const robot::StereoFrame flared = with_sun(near_axis);
  // Saturated at the sun, brighter than the scene everywhere (veiling glare).
  for (int dv = -3; dv <= 3; ++dv) {
    for (int du = -3; du <= 3; ++du) {
      const std::uint8_t* p = flared.left.Row(20 + dv) + 3 * (90 + du);
      EXPECT_EQ(p[0], 255);
      EXPECT_EQ(p[1], 255);
    }
  }
  EXPECT_GT(flared.left.Row(90)[3 * 5 + 1], 60);

  // A ghost beyond the centre, on the line from the sun through it (a quarter past the centre:
  // near pixel (57, 54)), is brighter than the halo alone at the same distance from the sun, at
  // pixel (124, 53) off that line (both 33 and 34 pixels from the sun's, the other way round).
  // A dimmer sun, so that neither saturates.
  SunInImage dim = near_axis;
  dim.intensity = 0.3;
  const robot::StereoFrame dim_flare = with_sun(dim);
  const int ghost_blue = dim_flare.left.Row(54)[3 * 57 + 2];
  const int halo_blue = dim_flare.left.Row(53)[3 * 124 + 2];
  EXPECT_GT(ghost_blue, halo_blue + 5) << ghost_blue << " vs " << halo_blue;
  EXPECT_LT(ghost_blue, 255);
  const robot::StereoFrame plain = with_sun({});
  EXPECT_EQ(plain.left.pixels, FlatFrame(60).left.pixels);

  // Far off axis: weaker; hidden or beyond the limit: nothing.
  SunInImage off_axis = near_axis;
  off_axis.off_axis_deg = 45;
  const robot::StereoFrame weaker = with_sun(off_axis);
  EXPECT_LT(weaker.left.Row(90)[3 * 5 + 1], flared.left.Row(90)[3 * 5 + 1]);
  off_axis.off_axis_deg = 61;
  EXPECT_EQ(with_sun(off_axis).left.pixels, plain.left.pixels);
  SunInImage hidden = near_axis;
  hidden.visible = false;
  EXPECT_EQ(with_sun(hidden).left.pixels, plain.left.pixels);
}

TEST(CameraEffects, BadConfigNamesTheField) {
  CameraEffects::Config config;
  config.exposure.min_gain = 5;
  config.exposure.max_gain = 2;
  try {
    CameraEffects effects(config);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exposure.min_gain"), std::string::npos) << e.what();
  }
  config = {};
  config.noise.full_well_e = 0;
  EXPECT_THROW(CameraEffects{config}, InputError);
}

}  // namespace
}  // namespace vtrb::sim
