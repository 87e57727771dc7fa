#include "sim/radiometric_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::sim {
namespace {

using Config = RadiometricCamera::Config;

/// The XB3's field of view at a quarter of its resolution, so that the tests stay fast.
robot::StereoRig SmallRig() {
  robot::StereoRig::Config config;
  config.width = 128;
  config.height = 96;
  config.focal_px = 388.4 / 4;
  return robot::StereoRig(config);
}

/// Both eyes at one radiance (cd/m^2 in every channel).
RadianceFrame Uniform(float nits, std::int64_t t_ns = 0) {
  RadianceFrame frame;
  frame.t_ns = t_ns;
  frame.left = RadianceImage(128, 96);
  frame.right = RadianceImage(128, 96);
  std::fill(frame.left.rgb.begin(), frame.left.rgb.end(), nits);
  std::fill(frame.right.rgb.begin(), frame.right.rgb.end(), nits);
  return frame;
}

/// A textured scene, different in each eye and channel, from 0 to about 20000 cd/m^2.
RadianceFrame Textured(std::int64_t t_ns = 0) {
  RadianceFrame frame = Uniform(0.0f, t_ns);
  for (std::size_t i = 0; i < frame.left.rgb.size(); ++i) {
    frame.left.rgb[i] = static_cast<float>(20000.0 * ((i * 37 + i / 3 * 11) % 1000) / 1000.0);
    frame.right.rgb[i] = static_cast<float>(15000.0 * ((i * 53 + 7) % 997) / 997.0);
  }
  return frame;
}

/// The defaults with the sensitivity these tests are written for: 225 e-/(cd/m^2 s), at which a
/// noon ground of 8000 cd/m^2 meters at 1 ms and unit gain (the figures below are round at it).
Config Reference() {
  Config config;
  config.sensor.sensitivity_e_per_nit_s = 225.0;
  return config;
}

/// No flare, no vignetting, no noise, linear response, manual 1 ms at unit gain: the output is
/// round(255 min(1, nits x 1 ms x sensitivity / full well)).
Config Plain() {
  Config config = Reference();
  config.optics.flare = false;
  config.optics.vignetting = false;
  config.sensor.noise = false;
  config.exposure.automatic = false;
  config.exposure.manual_time_s = 1e-3;
  config.exposure.manual_gain = 1.0;
  config.response_exponent = 1.0;
  return config;
}

/// The radiance that fills the well at 1 ms and unit gain at the reference sensitivity.
double FullScaleNitsAt1Ms() {
  const RadiometricCamera::Sensor sensor = Reference().sensor;
  return sensor.full_well_e / (1e-3 * sensor.sensitivity_e_per_nit_s);
}

/// Mean of all bytes of both eyes.
double MeanByte(const robot::StereoFrame& frame) {
  double sum = 0.0;
  for (const std::uint8_t b : frame.left.pixels) sum += b;
  for (const std::uint8_t b : frame.right.pixels) sum += b;
  return sum / static_cast<double>(frame.left.pixels.size() + frame.right.pixels.size());
}

int Byte(const robot::RgbImage& image, int col, int row, int channel) {
  return image.Row(row)[3 * col + channel];
}

TEST(RadiometricCamera, SameSeedAndFramesGiveIdenticalBytes) {
  const robot::StereoRig rig = SmallRig();
  const SunInEye sun{
      .visible = true, .u = 30, .v = 20, .off_axis_deg = 24, .illuminance_lux = {9e4f, 8e4f, 7e4f}};
  RadiometricCamera a(Config{}, rig);
  RadiometricCamera b(Config{}, rig);
  std::vector<robot::StereoFrame> first;
  for (int i = 0; i < 3; ++i) {
    const RadianceFrame radiance = Textured(i * 100'000'000LL);
    const robot::StereoFrame fa = a.Capture(radiance, {sun, sun});
    const robot::StereoFrame fb = b.Capture(radiance, {sun, sun});
    EXPECT_EQ(fa.left.pixels, fb.left.pixels);
    EXPECT_EQ(fa.right.pixels, fb.right.pixels);
    first.push_back(fa);
  }
  // The eyes draw from different streams: the same light gives different noise.
  const robot::StereoFrame same_light = a.Capture(Uniform(3000.0f, 300'000'000), {});
  EXPECT_NE(same_light.left.pixels, same_light.right.pixels);

  // Reset restarts the noise and the exposure history: the same frames give the same bytes.
  a.Reset();
  for (int i = 0; i < 3; ++i) {
    const robot::StereoFrame again = a.Capture(Textured(i * 100'000'000LL), {sun, sun});
    EXPECT_EQ(again.left.pixels, first[i].left.pixels) << i;
    EXPECT_EQ(again.right.pixels, first[i].right.pixels) << i;
  }
}

TEST(RadiometricCamera, AnotherSeedChangesOnlyTheNoise) {
  const robot::StereoRig rig = SmallRig();
  Config noisy;
  noisy.optics.flare = false;
  Config other = noisy;
  other.sensor.seed = 2;
  Config clean = noisy;
  clean.sensor.noise = false;
  Config clean_other = clean;
  clean_other.sensor.seed = 99;

  // Without noise the seed does nothing.
  const RadianceFrame scene = Uniform(5000.0f);
  const robot::StereoFrame c1 = RadiometricCamera(clean, rig).Capture(scene, {});
  const robot::StereoFrame c2 = RadiometricCamera(clean_other, rig).Capture(scene, {});
  EXPECT_EQ(c1.left.pixels, c2.left.pixels);
  EXPECT_EQ(c1.right.pixels, c2.right.pixels);

  // With noise, two seeds: different bytes, the same exposure, the same mean as without noise.
  RadiometricCamera first(noisy, rig);
  RadiometricCamera second(other, rig);
  RadiometricCamera quiet(clean, rig);
  for (int i = 0; i < 3; ++i) {
    const RadianceFrame radiance = Uniform(5000.0f * (i + 1), i * 100'000'000LL);
    const robot::StereoFrame a = first.Capture(radiance, {});
    const robot::StereoFrame b = second.Capture(radiance, {});
    const robot::StereoFrame q = quiet.Capture(radiance, {});
    EXPECT_NE(a.left.pixels, b.left.pixels);
    EXPECT_NE(a.right.pixels, b.right.pixels);
    EXPECT_EQ(first.exposure_time_s(), second.exposure_time_s());
    EXPECT_EQ(first.exposure_time_s(), quiet.exposure_time_s());
    EXPECT_EQ(first.gain(), quiet.gain());
    EXPECT_NEAR(MeanByte(a), MeanByte(q), 0.5);
    EXPECT_NEAR(MeanByte(b), MeanByte(q), 0.5);
  }
}

/// Mean and variance of the electrons recovered from the bytes of both eyes through the inverse
/// response curve and the gain, less the variance of the 8-bit rounding (Sheppard's correction,
/// the code step in electrons at the mean).
std::pair<double, double> RecoveredElectrons(const robot::StereoFrame& frame, const Config& config,
                                             double gain = 1.0) {
  const double inverse = 1.0 / config.response_exponent;
  const double full_well = config.sensor.full_well_e / gain;  // electrons at full scale
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t n = 0;
  for (const robot::RgbImage* image : {&frame.left, &frame.right}) {
    for (const std::uint8_t code : image->pixels) {
      const double e = full_well * std::pow(code / 255.0, inverse);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  const double variance = sum2 / n - mean * mean;
  const double code = 255.0 * std::pow(mean / full_well, config.response_exponent);
  const double step = full_well * inverse / 255.0 * std::pow(code / 255.0, inverse - 1.0);
  return {mean, variance - step * step / 12.0};
}

/// Least-squares line y = intercept + slope x.
std::pair<double, double> FitLine(const std::vector<std::pair<double, double>>& points) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : points) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = static_cast<double>(points.size());
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - slope * sx) / n, slope};
}

TEST(RadiometricCamera, NoiseVarianceGrowsWithTheSignalAboveTheReadNoiseFloor) {
  // Manual 1 ms at unit gain, default response curve; no ADC noise, to see the read noise alone.
  Config config = Plain();
  config.sensor.noise = true;
  config.response_exponent = Config{}.response_exponent;
  config.sensor.adc_noise_dn = 0.0;
  const double per_electron_nits = 1.0 / (1e-3 * config.sensor.sensitivity_e_per_nit_s);
  const robot::StereoRig rig = SmallRig();
  RadiometricCamera camera(config, rig);

  // The photon transfer curve: variance against mean, in electrons.
  std::vector<std::pair<double, double>> points;
  for (const double electrons : {50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0}) {
    const auto frame =
        camera.Capture(Uniform(static_cast<float>(electrons * per_electron_nits)), {});
    const auto [mean, variance] = RecoveredElectrons(frame, config);
    EXPECT_NEAR(mean, electrons, 0.01 * electrons);
    points.emplace_back(mean, variance);
  }
  const auto [intercept, slope] = FitLine(points);
  EXPECT_NEAR(slope, 1.0, 0.1);
  const double read2 = config.sensor.read_noise_e * config.sensor.read_noise_e;
  EXPECT_NEAR(intercept, read2, 0.3 * read2);

  // The ADC's noise after the gain adds to the floor: 0.5 counts of 255 at full well 10000 e-.
  config.sensor.adc_noise_dn = 0.5;
  RadiometricCamera with_adc(config, rig);
  const double adc_e = 0.5 / 255.0 * config.sensor.full_well_e;
  const auto [mean, variance] =
      RecoveredElectrons(with_adc.Capture(Uniform(100 * per_electron_nits), {}), config);
  EXPECT_NEAR(variance, mean + read2 + adc_e * adc_e, 0.1 * (mean + read2 + adc_e * adc_e));

  // At 4x gain the ADC's noise, after the gain, is a quarter as many electrons.
  config.exposure.manual_gain = 4.0;
  RadiometricCamera with_gain(config, rig);
  const auto [mean4, variance4] =
      RecoveredElectrons(with_gain.Capture(Uniform(100 * per_electron_nits), {}), config, 4.0);
  const double expected4 = mean4 + read2 + adc_e * adc_e / 16;
  EXPECT_NEAR(variance4, expected4, 0.1 * expected4);
}

TEST(RadiometricCamera, FewElectronsFollowThePoissonDistribution) {
  // One electron per count: full well 255 e-, linear response, no read or ADC noise.
  Config config = Plain();
  config.sensor.noise = true;
  config.sensor.full_well_e = 255.0;
  config.sensor.read_noise_e = 0.0;
  config.sensor.adc_noise_dn = 0.0;
  const double lambda = 1.5;
  const double nits = lambda / (1e-3 * config.sensor.sensitivity_e_per_nit_s);
  const robot::StereoFrame frame =
      RadiometricCamera(config, SmallRig()).Capture(Uniform(static_cast<float>(nits)), {});

  // The fractions of 0, 1 and 2 electrons are Poisson's (a clipped Gaussian would give 0.207 and
  // 0.293 for the first two).
  std::array<double, 4> fraction{};
  double n = 0.0;
  for (const robot::RgbImage* image : {&frame.left, &frame.right}) {
    for (const std::uint8_t code : image->pixels) {
      if (code < fraction.size()) fraction[code] += 1.0;
      n += 1.0;
    }
  }
  double factorial = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (k > 0) factorial *= k;
    const double poisson = std::exp(-lambda) * std::pow(lambda, k) / factorial;
    EXPECT_NEAR(fraction[k] / n, poisson, 0.006) << k << " electrons";
  }
}

TEST(RadiometricCamera, SaturationGivesFullScaleWithoutNoise) {
  const robot::StereoRig rig = SmallRig();
  Config config = Plain();
  config.sensor.noise = true;
  config.response_exponent = Config{}.response_exponent;
  const RadianceFrame blinding = Uniform(1e4f * static_cast<float>(FullScaleNitsAt1Ms()));
  const std::vector<std::uint8_t> full(128 * 96 * 3, 255);

  // Unit gain and 16x gain, manual; and automatic (the shortest time still saturates).
  for (const double gain : {1.0, 16.0}) {
    config.exposure.manual_gain = gain;
    const robot::StereoFrame frame = RadiometricCamera(config, rig).Capture(blinding, {});
    EXPECT_EQ(frame.left.pixels, full) << gain;
    EXPECT_EQ(frame.right.pixels, full) << gain;
  }
  RadiometricCamera automatic(Config{}, rig);
  const robot::StereoFrame frame = automatic.Capture(Uniform(1e10f), {});
  EXPECT_EQ(automatic.exposure_time_s(), Config{}.exposure.min_time_s);
  EXPECT_EQ(frame.left.pixels, full);
}

TEST(RadiometricCamera, VignettingIsCosFourthOfThePixelsRay) {
  const robot::StereoRig rig = SmallRig();
  Config config = Plain();
  config.optics.vignetting = true;
  // The centre at 250 of 255 counts.
  const float nits = static_cast<float>(250.0 / 255.0 * FullScaleNitsAt1Ms());
  const robot::StereoFrame frame = RadiometricCamera(config, rig).Capture(Uniform(nits), {});

  auto cos4 = [&](int col, int row) {
    const double f2 = rig.fu() * rig.fu();
    const double r2 = std::pow(col - rig.cu(), 2) + std::pow(row - rig.cv(), 2);
    return std::pow(f2 / (f2 + r2), 2);
  };
  const double expected = cos4(0, 0) / cos4(64, 48);
  for (const robot::RgbImage* image : {&frame.left, &frame.right}) {
    for (int k = 0; k < 3; ++k) {
      const double centre = Byte(*image, 64, 48, k);
      EXPECT_NEAR(Byte(*image, 0, 0, k) / centre, expected, 0.01 * expected);
      EXPECT_NEAR(Byte(*image, 127, 95, k) / centre, expected, 0.01 * expected);
      EXPECT_NEAR(Byte(*image, 127, 48, k) / centre, cos4(127, 48) / cos4(64, 48),
                  0.01 * cos4(127, 48));
    }
  }
  EXPECT_LT(expected, 0.5);  // about 0.36: a real fall-off, not a rounding
}

TEST(RadiometricCamera, ResponseCurveIsAPowerLawRoundedTo8Bits) {
  // A ramp of radiance across the image, noiseless at a fixed exposure: every byte is
  // round(255 signal^exponent), the signal the linear fraction of full scale.
  const robot::StereoRig rig = SmallRig();
  const double full_scale = FullScaleNitsAt1Ms();
  RadianceFrame ramp = Uniform(0.0f);
  for (std::size_t i = 0; i < ramp.left.rgb.size(); ++i) {
    ramp.left.rgb[i] = static_cast<float>(full_scale * std::pow(i / 36863.0, 3.0));
    ramp.right.rgb[i] = static_cast<float>(full_scale * (i / 36863.0));
  }
  for (const double exponent : {1.0 / 2.2, 1.0, 0.6}) {
    Config config = Plain();
    config.response_exponent = exponent;
    const robot::StereoFrame frame = RadiometricCamera(config, rig).Capture(ramp, {});
    const double per_nit = 1e-3 * config.sensor.sensitivity_e_per_nit_s / config.sensor.full_well_e;
    int wrong = 0;
    for (const auto& [in, out] :
         {std::pair{&ramp.left, &frame.left}, {&ramp.right, &frame.right}}) {
      for (std::size_t i = 0; i < in->rgb.size(); ++i) {
        const double signal = std::min(1.0, static_cast<double>(in->rgb[i]) * per_nit);
        const double exact = 255.0 * std::pow(signal, exponent);
        // Leave out values within float rounding of a code boundary.
        if (std::abs(exact - std::floor(exact) - 0.5) < 1e-4) continue;
        wrong += out->pixels[i] != std::lround(exact);
      }
    }
    EXPECT_EQ(wrong, 0) << exponent;
  }
}

TEST(RadiometricCamera, FirstAutomaticFrameJumpsToTheTarget) {
  // Noon ground (8000 cd/m^2): 1 ms at unit gain at the reference sensitivity.
  Config config = Reference();
  config.optics = Plain().optics;
  config.sensor.noise = false;
  config.response_exponent = 1.0;
  RadiometricCamera camera(config, SmallRig());
  const robot::StereoFrame frame = camera.Capture(Uniform(8000.0f, 5'000'000'000LL), {});
  EXPECT_NEAR(camera.exposure_time_s(), 1e-3, 1e-9);
  EXPECT_EQ(camera.gain(), 1.0);
  const int target_code = static_cast<int>(std::lround(255 * config.exposure.target));
  for (const std::uint8_t b : frame.left.pixels) ASSERT_EQ(b, target_code);

  // With the default response curve the ground is mid-grey.
  config.response_exponent = Config{}.response_exponent;
  const robot::StereoFrame encoded =
      RadiometricCamera(config, SmallRig()).Capture(Uniform(8000), {});
  EXPECT_NEAR(MeanByte(encoded), 255 * std::pow(config.exposure.target, 1 / 2.2), 0.5);
}

TEST(RadiometricCamera, AutomaticExposureSettlesOnADarkerSceneWithTheLag) {
  // Defaults (noise, vignetting), no sun: a noon ground, then a scene 100 times darker.
  const Config config = Reference();
  RadiometricCamera camera(config, SmallRig());
  const double bright_mean = MeanByte(camera.Capture(Uniform(8000.0f, 0), {}));
  const double product0 = camera.exposure_time_s() * camera.gain();

  // 100 ms later the exposure has moved part of the way, in log space, time first.
  camera.Capture(Uniform(80.0f, 100'000'000), {});
  const double alpha = 1.0 - std::exp(-0.1 / config.exposure.time_constant_s);
  const double product1 = camera.exposure_time_s() * camera.gain();
  EXPECT_NEAR(std::log(product1 / product0), alpha * std::log(100.0), 1e-6);
  EXPECT_EQ(camera.gain(), 1.0);

  // After ten time constants: the same mean output (at 60 ms and 1.67x gain).
  robot::StereoFrame dark;
  for (int i = 2; i <= 51; ++i) dark = camera.Capture(Uniform(80.0f, i * 100'000'000LL), {});
  EXPECT_NEAR(camera.exposure_time_s(), config.exposure.max_time_s, 1e-12);
  EXPECT_NEAR(camera.gain(), 100 * product0 / config.exposure.max_time_s, 1e-3);
  EXPECT_NEAR(MeanByte(dark), bright_mean, 0.03 * bright_mean);
}

TEST(RadiometricCamera, ExposureRaisesTimeBeforeGainWithinItsLimits) {
  Config config = Reference();
  config.optics.flare = false;
  config.optics.vignetting = false;
  const RadiometricCamera::Exposure& x = config.exposure;
  auto settle = [&](float nits) {
    RadiometricCamera camera(config, SmallRig());
    camera.Capture(Uniform(nits), {});
    return std::pair{camera.exposure_time_s(), camera.gain()};
  };

  // Ten times darker than noon: time only.
  auto [time, gain] = settle(800.0f);
  EXPECT_NEAR(time, 1e-2, 1e-9);
  EXPECT_EQ(gain, 1.0);
  // A hundred times darker: the longest time, then gain.
  std::tie(time, gain) = settle(80.0f);
  EXPECT_EQ(time, x.max_time_s);
  EXPECT_NEAR(gain, 1e-1 / x.max_time_s, 1e-6);
  // Too dark for both: at the limits.
  std::tie(time, gain) = settle(1e-3f);
  EXPECT_EQ(time, x.max_time_s);
  EXPECT_EQ(gain, x.max_gain);
  std::tie(time, gain) = settle(0.0f);
  EXPECT_EQ(time, x.max_time_s);
  EXPECT_EQ(gain, x.max_gain);
  // Too bright for the shortest time.
  std::tie(time, gain) = settle(1e9f);
  EXPECT_EQ(time, x.min_time_s);
  EXPECT_EQ(gain, x.min_gain);

  // While following a change the exposure stays within the limits too.
  RadiometricCamera camera(config, SmallRig());
  for (int i = 0; i < 40; ++i) {
    camera.Capture(Uniform(i % 20 < 10 ? 1e9f : 1e-3f, i * 100'000'000LL), {});
    EXPECT_GE(camera.exposure_time_s(), x.min_time_s);
    EXPECT_LE(camera.exposure_time_s(), x.max_time_s);
    EXPECT_GE(camera.gain(), x.min_gain);
    EXPECT_LE(camera.gain(), x.max_gain);
    EXPECT_TRUE(camera.gain() == x.min_gain || camera.exposure_time_s() == x.max_time_s);
  }
}

TEST(RadiometricCamera, ExposureDoesNotWindUpBeyondItsLimits) {
  // Long in a scene too dark for the limits, then one that needs half the longest exposure: the
  // very next frame moves from the limit, not from an exposure beyond it.
  Config config = Reference();
  config.optics = Plain().optics;
  config.sensor.noise = false;
  const RadiometricCamera::Exposure& x = config.exposure;
  RadiometricCamera camera(config, SmallRig());
  for (int i = 0; i < 30; ++i) camera.Capture(Uniform(1e-3f, i * 100'000'000LL), {});
  const double highest = x.max_time_s * x.max_gain;
  EXPECT_EQ(camera.exposure_time_s() * camera.gain(), highest);
  const double wanted = highest / 2;
  const float nits = static_cast<float>(x.target * config.sensor.full_well_e /
                                        (config.sensor.sensitivity_e_per_nit_s * wanted));
  camera.Capture(Uniform(nits, 30 * 100'000'000LL), {});
  const double alpha = 1.0 - std::exp(-0.1 / x.time_constant_s);
  EXPECT_NEAR(std::log(camera.exposure_time_s() * camera.gain() / highest), alpha * std::log(0.5),
              1e-6);
}

/// Both eyes: `ground` cd/m^2 in the rows [row0, row1) and `other` elsewhere.
RadianceFrame Bands(float other, float ground, int row0, int row1) {
  RadianceFrame frame = Uniform(other);
  for (RadianceImage* eye : {&frame.left, &frame.right}) {
    for (int row = row0; row < row1; ++row)
      std::fill(eye->Row(row), eye->Row(row) + 128 * 3, ground);
  }
  return frame;
}

TEST(RadiometricCamera, ExposureMetersTheLowerTwoThirdsWithClipping) {
  Config config = Reference();
  config.optics = Plain().optics;
  config.sensor.noise = false;
  config.response_exponent = 1.0;

  // A sky 100 times brighter than the ground in the upper third does not count.
  RadiometricCamera camera(config, SmallRig());
  camera.Capture(Bands(8e5f, 8000.0f, 32, 96), {});
  EXPECT_NEAR(camera.exposure_time_s(), 1e-3, 1e-9);

  // Glare in the bottom eighth of the metered rows clips at full scale and counts as full scale
  // only: the mean of the lower two thirds is the target, the ground well exposed (a mean of the
  // unclipped light would leave the ground at 0.0014 of full scale).
  const robot::StereoFrame frame = camera.Capture(Bands(1000.0f, 1e6f, 88, 96), {});
  double sum = 0.0;
  for (int row = 32; row < 96; ++row) {
    for (int i = 0; i < 128 * 3; ++i) sum += frame.left.Row(row)[i] / 255.0;
  }
  EXPECT_NEAR(sum / (64 * 128 * 3), config.exposure.target, 0.02 * config.exposure.target);
  EXPECT_EQ(frame.left.Row(60)[0], std::lround(255 * (0.18 - 0.125) / 0.875));
}

TEST(RadiometricCamera, ManualExposureIgnoresTheScene) {
  Config config = Plain();
  config.exposure.manual_time_s = 2e-3;
  config.exposure.manual_gain = 2.0;
  RadiometricCamera camera(config, SmallRig());
  const double per_nit = 2e-3 * 2.0 * config.sensor.sensitivity_e_per_nit_s /
                         config.sensor.full_well_e;  // linear signal per cd/m^2
  for (const float nits : {3000.0f, 30.0f, 300.0f}) {
    const robot::StereoFrame frame = camera.Capture(Uniform(nits), {});
    EXPECT_EQ(camera.exposure_time_s(), 2e-3);
    EXPECT_EQ(camera.gain(), 2.0);
    EXPECT_EQ(frame.left.pixels[0], std::lround(255 * nits * per_nit)) << nits;
  }
}

TEST(RadiometricCamera, SunInViewAddsAFlareThatFadesWithDistanceAndAngle) {
  // A dark scene at the noon exposure (manual 1 ms, unit gain), the default lens and response.
  Config config = Plain();
  config.optics = Config{}.optics;
  config.response_exponent = Config{}.response_exponent;
  const robot::StereoRig rig = SmallRig();
  const RadianceFrame scene = Uniform(200.0f);
  auto capture = [&](const SunInEye& sun) {
    return RadiometricCamera(config, rig).Capture(scene, {sun, sun});
  };
  const robot::StereoFrame plain = capture({});
  SunInEye sun{
      .visible = true, .u = 30, .v = 20, .off_axis_deg = 0, .illuminance_lux = {1e5f, 1e5f, 1e5f}};
  sun.off_axis_deg =
      std::atan(std::hypot(sun.u - rig.cu(), sun.v - rig.cv()) / rig.fu()) * 180 / std::numbers::pi;
  const robot::StereoFrame flared = capture(sun);

  // Light everywhere (veiling glare), saturated at the sun, falling off along a row from it
  // (away from the ghosts' line).
  for (std::size_t i = 0; i < plain.left.pixels.size(); ++i) {
    ASSERT_GT(flared.left.pixels[i], plain.left.pixels[i]) << i;
  }
  EXPECT_EQ(Byte(flared.left, 30, 20, 1), 255);
  EXPECT_EQ(Byte(flared.left, 31, 21, 1), 255);
  for (int col = 31; col < 128; ++col) {
    ASSERT_LE(Byte(flared.left, col, 20, 1), Byte(flared.left, col - 1, 20, 1)) << col;
  }
  EXPECT_LT(Byte(flared.left, 127, 20, 1), 200);
  EXPECT_EQ(flared.right.pixels, flared.left.pixels);  // same sun pixel, no noise

  // The ghost a quarter past the image centre (blue tinted) is brighter than the halo alone at
  // the same distance from the sun, off the ghosts' line.
  const double gu = sun.u + 1.25 * (rig.cu() - sun.u);
  const double gv = sun.v + 1.25 * (rig.cv() - sun.v);
  const int ghost =
      Byte(flared.left, static_cast<int>(std::lround(gu)), static_cast<int>(std::lround(gv)), 2);
  const double distance = std::hypot(gu - sun.u, gv - sun.v);
  const int halo = Byte(flared.left, static_cast<int>(std::lround(sun.u + distance)), 20, 2);
  EXPECT_GT(ghost, halo + 5) << ghost << " vs " << halo;
  EXPECT_LT(ghost, 255);

  // Further off axis: weaker; hidden, or beyond max_off_axis_deg: nothing.
  SunInEye off_axis = sun;
  off_axis.off_axis_deg = 50;
  EXPECT_LT(Byte(capture(off_axis).left, 120, 90, 1), Byte(flared.left, 120, 90, 1));
  off_axis.off_axis_deg = config.optics.max_off_axis_deg + 0.1;
  EXPECT_EQ(capture(off_axis).left.pixels, plain.left.pixels);
  SunInEye hidden = sun;
  hidden.visible = false;
  EXPECT_EQ(capture(hidden).left.pixels, plain.left.pixels);
  config.optics.flare = false;
  EXPECT_EQ(capture(sun).left.pixels, plain.left.pixels);
}

TEST(RadiometricCamera, FlareKeepsTheOldLookAtNoon) {
  // The XB3 rig, the noon exposure (8000 cd/m^2 to the target: 1 ms, unit gain), a black scene,
  // linear output and an overhead sun of 100 klux on the optical axis: veiling glare of 0.08 of
  // full scale, a core saturated to about 20 px, a halo of about 70 px (CameraEffects' defaults).
  Config config = Plain();
  config.optics.flare = true;
  const robot::StereoRig rig{robot::StereoRig::Config{}};
  RadianceFrame black;
  black.left = RadianceImage(rig.width(), rig.height());
  black.right = black.left;
  const SunInEye sun{.visible = true,
                     .u = 255.5,
                     .v = 191.5,
                     .off_axis_deg = 0,
                     .illuminance_lux = {1e5f, 1e5f, 1e5f}};
  const robot::StereoFrame frame = RadiometricCamera(config, rig).Capture(black, {sun, sun});
  auto at = [&](int dx) { return frame.left.Row(191)[3 * (255 + dx) + 1] / 255.0; };
  EXPECT_NEAR(frame.left.Row(0)[1] / 255.0, 0.08, 0.015);  // the corner: veil and a little halo
  int saturated = 0;
  while (at(saturated + 1) >= 1.0) ++saturated;
  EXPECT_GE(saturated, 15);
  EXPECT_LE(saturated, 30);
  EXPECT_NEAR(at(70), 0.32, 0.03);  // veil 0.08 and halo 0.24
  EXPECT_LT(at(200), 0.5 * at(70));
}

TEST(RadiometricCamera, FlareFieldFollowsTheSun) {
  // One camera with the sun moving (and the kept field) gives what fresh cameras give.
  Config config = Plain();
  config.optics.flare = true;
  const robot::StereoRig rig = SmallRig();
  RadiometricCamera moving(config, rig);
  SunInEye sun{
      .visible = true, .u = 30, .v = 20, .off_axis_deg = 20, .illuminance_lux = {3e3f, 2e3f, 1e3f}};
  for (const double u : {30.0, 30.0, 90.0, 90.0}) {
    sun.u = u;
    for (const float lux : {3e3f, 6e3f}) {
      sun.illuminance_lux[0] = lux;
      const robot::StereoFrame frame = moving.Capture(Uniform(100.0f), {sun, sun});
      EXPECT_EQ(frame.left.pixels,
                RadiometricCamera(config, rig).Capture(Uniform(100.0f), {sun, sun}).left.pixels);
    }
  }
}

TEST(RadiometricCamera, FlareTakesTheSunsColour) {
  // A red sun adds red light only.
  Config config = Plain();
  config.optics.flare = true;
  const SunInEye sun{
      .visible = true, .u = 30, .v = 20, .off_axis_deg = 20, .illuminance_lux = {1e5f, 0.0f, 0.0f}};
  const robot::StereoFrame frame =
      RadiometricCamera(config, SmallRig()).Capture(Uniform(0), {sun, sun});
  for (std::size_t i = 0; i < frame.left.pixels.size(); i += 3) {
    ASSERT_GT(frame.left.pixels[i], 0) << i;
    ASSERT_EQ(frame.left.pixels[i + 1], 0) << i;
    ASSERT_EQ(frame.left.pixels[i + 2], 0) << i;
  }
}

TEST(RadiometricCamera, SunInViewShortensTheAutomaticExposure) {
  Config config = Reference();
  config.sensor.noise = false;
  RadiometricCamera camera(config, SmallRig());
  camera.Capture(Uniform(8000.0f), {});
  const double without = camera.exposure_time_s();
  camera.Reset();
  const SunInEye sun{.visible = true,
                     .u = 64,
                     .v = 40,
                     .off_axis_deg = 4.7,
                     .illuminance_lux = {1e5f, 1e5f, 1e5f}};
  camera.Capture(Uniform(8000.0f), {sun, sun});
  EXPECT_LT(camera.exposure_time_s(), 0.8 * without);
}

TEST(RadiometricCamera, CopiesTimeAndDepthAndChecksTheImageSize) {
  RadiometricCamera camera(Config{}, SmallRig());
  RadianceFrame radiance = Uniform(1000.0f, 123'456'789);
  radiance.left_depth = robot::DepthImage{128, 96, std::vector<float>(128 * 96, 4.5f)};
  const robot::StereoFrame frame = camera.Capture(radiance, {});
  EXPECT_EQ(frame.t_ns, 123'456'789);
  ASSERT_TRUE(frame.left_depth.has_value());
  EXPECT_EQ(frame.left_depth->metres, radiance.left_depth->metres);
  EXPECT_EQ(frame.left.width, 128);
  EXPECT_EQ(frame.right.height, 96);
  radiance.right = RadianceImage(64, 48);
  EXPECT_THROW(camera.Capture(radiance, {}), InvariantError);
}

TEST(RadiometricCamera, ValidateNamesTheBadField) {
  const std::vector<std::pair<std::string, std::function<void(Config&)>>> cases = {
      {"optics.max_off_axis_deg", [](Config& c) { c.optics.max_off_axis_deg = 0; }},
      {"optics.core_fraction", [](Config& c) { c.optics.core_fraction = -0.1; }},
      {"optics.core_radius_deg", [](Config& c) { c.optics.core_radius_deg = 0; }},
      {"optics.halo_fraction", [](Config& c) { c.optics.halo_fraction = 2; }},
      {"optics.halo_radius_deg", [](Config& c) { c.optics.halo_radius_deg = 90; }},
      {"optics.veil_fraction", [](Config& c) { c.optics.veil_fraction = std::nan(""); }},
      {"optics.ghost_fraction", [](Config& c) { c.optics.ghost_fraction = -1; }},
      {"optics.core_fraction + halo_fraction", [](Config& c) { c.optics.veil_fraction = 0.5; }},
      {"exposure.target", [](Config& c) { c.exposure.target = 1.0; }},
      {"exposure.min_time_s", [](Config& c) { c.exposure.min_time_s = 0.1; }},
      {"exposure.max_time_s", [](Config& c) { c.exposure.max_time_s = 2; }},
      {"exposure.min_gain", [](Config& c) { c.exposure.min_gain = 0.5; }},
      {"exposure.max_gain", [](Config& c) { c.exposure.max_gain = 1e4; }},
      {"exposure.time_constant_s", [](Config& c) { c.exposure.time_constant_s = -1; }},
      {"exposure.manual_time_s",
       [](Config& c) {
         c.exposure.automatic = false;
         c.exposure.manual_time_s = 0.5;
       }},
      {"exposure.manual_gain",
       [](Config& c) {
         c.exposure.automatic = false;
         c.exposure.manual_gain = 32;
       }},
      {"sensor.sensitivity_e_per_nit_s", [](Config& c) { c.sensor.sensitivity_e_per_nit_s = 0; }},
      {"sensor.full_well_e", [](Config& c) { c.sensor.full_well_e = 5; }},
      {"sensor.read_noise_e", [](Config& c) { c.sensor.read_noise_e = -1; }},
      {"sensor.adc_noise_dn", [](Config& c) { c.sensor.adc_noise_dn = 101; }},
      {"response_exponent", [](Config& c) { c.response_exponent = 2.2; }},
  };
  EXPECT_NO_THROW(Config{}.Validate());
  const robot::StereoRig rig = SmallRig();
  for (const auto& [field, spoil] : cases) {
    Config config = Reference();
    spoil(config);
    try {
      RadiometricCamera camera(config, rig);
      ADD_FAILURE() << field << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  // A manual time outside the limits is fine while the exposure is automatic.
  Config automatic;
  automatic.exposure.manual_time_s = 0.5;
  EXPECT_NO_THROW(automatic.Validate());
}

}  // namespace
}  // namespace vtrb::sim
