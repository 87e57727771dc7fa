#include "sim/camera_effects.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot/util/hash.h"
#include "robot/util/input_error.h"
#include "sim/sensor_math.h"

namespace vtrb::sim {
namespace {

constexpr int kToByteSteps = 65535;
constexpr int kNormalBits = 12;

void Require(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw InputError("camera: " + field + " must be " + allowed);
}

/// A ghost of the lens: a soft disc on the line from the sun through the image centre.
struct Ghost {
  double along;      ///< 0 at the sun, 1 at the image centre, 2 mirrored through it
  double radius_px;  ///< at 512 pixels of width
  double amplitude;
  std::array<float, 3> tint;
};
constexpr std::array<Ghost, 6> kGhosts{{{0.45, 9, 1.0, {0.6f, 1.0f, 0.6f}},
                                        {0.8, 22, 0.5, {1.0f, 0.6f, 0.3f}},
                                        {1.25, 14, 0.8, {0.5f, 0.7f, 1.0f}},
                                        {1.6, 34, 0.35, {1.0f, 0.9f, 0.5f}},
                                        {1.9, 11, 0.9, {0.9f, 0.5f, 1.0f}},
                                        {2.3, 48, 0.25, {0.6f, 0.9f, 1.0f}}}};
constexpr std::array<float, 3> kSunTint{1.0f, 0.88f, 0.70f};

}  // namespace

SunInImage LocateSun(const World& world, const Pose3& T_world_camera, const robot::StereoRig& rig,
                     const Lighting& lighting) {
  SunInImage sun;
  const Eigen::Vector3d to_sun = lighting.to_sun_world.normalized();
  const Eigen::Vector3d d = T_world_camera.linear().transpose() * to_sun;
  sun.off_axis_deg = std::acos(std::clamp(d.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi;

  // The disc is blinding until it touches the horizon, whatever the light it sheds on the scene.
  const double elevation_deg =
      std::asin(std::clamp(to_sun.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
  sun.intensity = SmoothStep(-1.0, 3.0, elevation_deg);
  if (sun.intensity <= 0.0 || d.z() <= 1e-6) return sun;

  // Project, then ask the world whether anything stands in the way.
  sun.u = rig.cu() + rig.fu() * d.x() / d.z();
  sun.v = rig.cv() + rig.fv() * d.y() / d.z();
  sun.visible = !world.RayBlocked(T_world_camera.translation(), to_sun);
  return sun;
}

std::array<SunInImage, 2> LocateSunInEyes(const World& world, const Lighting& lighting) {
  const Pose3 T_world_vehicle = world.T_world_vehicle();
  const robot::StereoRig& rig = world.rig();
  return {LocateSun(world, T_world_vehicle * rig.T_vehicle_left(), rig, lighting),
          LocateSun(world, T_world_vehicle * rig.T_vehicle_right(), rig, lighting)};
}

void CameraEffects::Config::Validate() const {
  Require(gamma >= 1.0 && gamma <= 3.0, "gamma", "in [1, 3]");
  Require(flare.max_off_axis_deg > 0 && flare.max_off_axis_deg <= 180, "flare.max_off_axis_deg",
          "in (0, 180]");
  Require(flare.veil >= 0 && flare.veil <= 10, "flare.veil", "in [0, 10]");
  Require(flare.core >= 0 && flare.core <= 1000, "flare.core", "in [0, 1000]");
  Require(flare.core_radius_px > 0 && flare.core_radius_px <= 1000, "flare.core_radius_px",
          "in (0, 1000]");
  Require(flare.halo >= 0 && flare.halo <= 100, "flare.halo", "in [0, 100]");
  Require(flare.halo_radius_px > 0 && flare.halo_radius_px <= 5000, "flare.halo_radius_px",
          "in (0, 5000]");
  Require(flare.ghosts >= 0 && flare.ghosts <= 10, "flare.ghosts", "in [0, 10]");
  Require(exposure.target > 0 && exposure.target < 1, "exposure.target", "in (0, 1)");
  Require(exposure.min_gain > 0 && exposure.min_gain <= exposure.max_gain, "exposure.min_gain",
          "in (0, max_gain]");
  Require(exposure.max_gain <= 1000, "exposure.max_gain", "in [min_gain, 1000]");
  Require(exposure.time_constant_s >= 0 && exposure.time_constant_s <= 100,
          "exposure.time_constant_s", "in [0, 100] s");
  Require(noise.full_well_e >= 10 && noise.full_well_e <= 1e7, "noise.full_well_e",
          "in [10, 1e7] electrons");
  Require(noise.read_noise_e >= 0 && noise.read_noise_e <= 1000, "noise.read_noise_e",
          "in [0, 1000] electrons");
  Require(noise.adc_noise_dn >= 0 && noise.adc_noise_dn <= 100, "noise.adc_noise_dn",
          "in [0, 100] counts");
}

CameraEffects::CameraEffects(const Config& config) : config_(config) {
  config_.Validate();

  // Tables: 8-bit values to light, light to 8-bit values, and normal quantiles.
  const double gamma = config_.gamma;
  for (int i = 0; i < 256; ++i) to_linear_[i] = static_cast<float>(std::pow(i / 255.0, gamma));
  to_byte_.resize(kToByteSteps + 1);
  for (int i = 0; i <= kToByteSteps; ++i) {
    to_byte_[i] = static_cast<std::uint8_t>(
        std::lround(255.0 * std::pow(static_cast<double>(i) / kToByteSteps, 1.0 / gamma)));
  }
  const int cells = 1 << kNormalBits;
  normal_table_.resize(cells);
  for (int i = 0; i < cells; ++i) {
    normal_table_[i] = static_cast<float>(NormalQuantile((i + 0.5) / cells));
  }
  Reset();
}

void CameraEffects::Reset() {
  // Two streams from one seed: the right eye's seed is the left's, mixed.
  rng_left_.seed(config_.noise.seed);
  rng_right_.seed(Mix64(config_.noise.seed));
  gain_ = 1.0;
  last_t_ns_.reset();
}

void CameraEffects::AddFlare(const SunInImage& sun, int width, int height,
                             std::vector<float>& linear) {
  const Flare& f = config_.flare;
  if (!f.enabled || !sun.visible || sun.off_axis_deg >= f.max_off_axis_deg) return;
  const double strength =
      sun.intensity * (1.0 - SmoothStep(0.0, f.max_off_axis_deg, sun.off_axis_deg));
  if (strength <= 0.0) return;

  // The flare's light per pixel (one channel, tinted when added). Both eyes of a rectified rig
  // see the sun at the same pixel, so the second eye reuses the first's field.
  const bool same = flare_field_valid_ && flare_key_[0] == sun.u && flare_key_[1] == sun.v &&
                    flare_key_[2] == strength &&
                    flare_field_.size() == static_cast<std::size_t>(width) * height;
  if (!same) {
    flare_field_.assign(static_cast<std::size_t>(width) * height, 0.0f);

    // Veiling glare and bloom: a uniform veil, a saturating core and a wide halo around the sun.
    const float inv_core2 = static_cast<float>(1.0 / (f.core_radius_px * f.core_radius_px));
    const float inv_halo2 = static_cast<float>(1.0 / (f.halo_radius_px * f.halo_radius_px));
    const float veil = static_cast<float>(strength * f.veil);
    const float core = static_cast<float>(strength * f.core);
    const float halo = static_cast<float>(strength * 2.0 * f.halo);
    const float su = static_cast<float>(sun.u);
    for (int row = 0; row < height; ++row) {
      const float dy = static_cast<float>(row - sun.v);
      float* out = flare_field_.data() + static_cast<std::size_t>(row) * width;
      for (int col = 0; col < width; ++col) {
        const float dx = static_cast<float>(col) - su;
        const float r2 = dx * dx + dy * dy;
        const float c = 1.0f / (1.0f + r2 * inv_core2);
        out[col] = veil + core * c * c + halo / (1.0f + r2 * inv_halo2);
      }
    }
    flare_key_ = {sun.u, sun.v, strength};
    flare_field_valid_ = true;
  }
  const float* field = flare_field_.data();
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  for (std::size_t i = 0; i < pixels; ++i) {
    float* p = linear.data() + 3 * i;
    p[0] += field[i] * kSunTint[0];
    p[1] += field[i] * kSunTint[1];
    p[2] += field[i] * kSunTint[2];
  }

  // Ghosts along the line from the sun through the image centre, sized with the image.
  const double cu = 0.5 * (width - 1);
  const double cv = 0.5 * (height - 1);
  const double scale = width / 512.0;
  for (const Ghost& ghost : kGhosts) {
    const double gu = sun.u + ghost.along * (cu - sun.u);
    const double gv = sun.v + ghost.along * (cv - sun.v);
    const double radius = ghost.radius_px * scale;
    const double edge = 0.3 * radius;
    const float amplitude = static_cast<float>(strength * f.ghosts * ghost.amplitude);
    const int row0 = std::max(0, static_cast<int>(std::floor(gv - radius)));
    const int row1 = std::min(height - 1, static_cast<int>(std::ceil(gv + radius)));
    const int col0 = std::max(0, static_cast<int>(std::floor(gu - radius)));
    const int col1 = std::min(width - 1, static_cast<int>(std::ceil(gu + radius)));
    for (int row = row0; row <= row1; ++row) {
      float* p = linear.data() + (static_cast<std::size_t>(row) * width + col0) * 3;
      for (int col = col0; col <= col1; ++col, p += 3) {
        const double d = std::hypot(col - gu, row - gv);
        const float w = amplitude * static_cast<float>(std::clamp((radius - d) / edge, 0.0, 1.0));
        for (int k = 0; k < 3; ++k) p[k] += w * ghost.tint[k];
      }
    }
  }
}

void CameraEffects::Finish(std::vector<float>& linear, std::mt19937_64& rng,
                           robot::RgbImage& image) {
  const Noise& n = config_.noise;
  const std::size_t count = linear.size();
  const float gain = static_cast<float>(gain_);

  // Standard normal draws for every sample: five 12-bit table indices from each 64-bit draw.
  if (n.enabled) {
    normals_.resize(count);
    FillNormals(rng, normal_table_, kNormalBits, count, normals_);
  }

  // Gain, then shot + read noise (variance in full-scale units), clip (a tight loop the compiler
  // vectorises).
  const float shot = static_cast<float>(gain_ / n.full_well_e);
  const float read = static_cast<float>(n.read_noise_e * gain_ / n.full_well_e);
  const float adc = static_cast<float>(n.adc_noise_dn / 255.0);
  const float floor_variance = read * read + adc * adc;
  float* value = linear.data();
  if (n.enabled) {
    const float* z = normals_.data();
    for (std::size_t i = 0; i < count; ++i) {
      const float v = value[i] * gain;
      const float noisy = v + std::sqrt(v * shot + floor_variance) * z[i];
      value[i] = std::min(1.0f, std::max(0.0f, noisy));
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      value[i] = std::min(1.0f, std::max(0.0f, value[i] * gain));
    }
  }

  // Back to 8 bits.
  std::uint8_t* out = image.pixels.data();
  if (config_.gamma == 1.0) {
    for (std::size_t i = 0; i < count; ++i) {
      out[i] = static_cast<std::uint8_t>(value[i] * 255.0f + 0.5f);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      out[i] = to_byte_[static_cast<std::size_t>(value[i] * kToByteSteps + 0.5f)];
    }
  }
}

void CameraEffects::Apply(const std::array<SunInImage, 2>& sun, robot::StereoFrame& frame) {
  std::array<robot::RgbImage*, 2> eyes{&frame.left, &frame.right};
  flare_field_valid_ = false;

  // Light reaching the sensor: the render in linear light plus the flare.
  for (int e = 0; e < 2; ++e) {
    const robot::RgbImage& image = *eyes[e];
    std::vector<float>& linear = linear_[e];
    linear.resize(image.pixels.size());
    for (std::size_t i = 0; i < linear.size(); ++i) linear[i] = to_linear_[image.pixels[i]];
    AddFlare(sun[e], image.width, image.height, linear);
  }

  // Auto-exposure: meter the lower two thirds of both eyes (every 4th pixel of every 4th row,
  // clipped at full scale) and move the gain towards its target, in log space, with the lag of the
  // time constant.
  const Exposure& x = config_.exposure;
  if (x.enabled) {
    double sum = 0.0;
    std::size_t samples = 0;
    for (int e = 0; e < 2; ++e) {
      const int width = eyes[e]->width;
      for (int row = eyes[e]->height / 3; row < eyes[e]->height; row += 4) {
        const float* p = linear_[e].data() + static_cast<std::size_t>(row) * width * 3;
        for (int col = 2; col < width; col += 4) {
          sum += std::min(1.0f, (p[3 * col] + p[3 * col + 1] + p[3 * col + 2]) / 3.0f);
          ++samples;
        }
      }
    }
    const double mean = samples > 0 ? sum / samples : x.target;
    const double wanted = std::clamp(x.target / std::max(mean, 1e-6), x.min_gain, x.max_gain);
    const bool jump = !last_t_ns_ || frame.t_ns <= *last_t_ns_ || x.time_constant_s <= 0.0;
    if (jump) {
      gain_ = wanted;
    } else {
      const double dt_s = static_cast<double>(frame.t_ns - *last_t_ns_) * 1e-9;
      const double alpha = 1.0 - std::exp(-dt_s / x.time_constant_s);
      gain_ = std::exp(std::log(gain_) + alpha * (std::log(wanted) - std::log(gain_)));
    }
  } else {
    gain_ = 1.0;
  }
  last_t_ns_ = frame.t_ns;

  // Noise, clipping and 8-bit output per eye, each from its own stream.
  Finish(linear_[0], rng_left_, frame.left);
  Finish(linear_[1], rng_right_, frame.right);
}

}  // namespace vtrb::sim
