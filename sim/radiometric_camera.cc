#include "sim/radiometric_camera.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "robot/util/check.h"
#include "robot/util/hash.h"
#include "robot/util/input_error.h"
#include "sim/sensor_math.h"

namespace vtrb::sim {
namespace {

constexpr int kNormalBits = 12;
/// Float bits dropped to index the code table: cells of 2^-10 relative width, narrower than
/// the gap between two codes' thresholds for any exponent <= 1, so a cell holds at most one.
constexpr int kCodeShift = 13;
/// Below this mean (electrons) shot noise is drawn from the exact Poisson distribution.
constexpr float kPoissonBelowE = 20.0f;
/// The ghosts' soft edge: full brightness out to this fraction of the radius, then a linear ramp.
constexpr double kGhostInner = 0.7;

void Require(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw InputError("radiometric camera: " + field + " must be " + allowed);
}

bool In(double x, double low, double high) { return x >= low && x <= high; }

/// Area of a ghost's soft disc of unit radius (weight 1 inside kGhostInner, a linear ramp to 0 at
/// the rim), so that a ghost's peak radiance carries its share of the light.
double SoftDiscArea() {
  const double a = kGhostInner;
  return std::numbers::pi * a * a +
         2.0 * std::numbers::pi / (1.0 - a) * (1.0 / 6.0 - a * a / 2.0 + a * a * a / 3.0);
}

/// A ghost of the lens: a soft disc on the line from the sun through the image centre. The
/// positions, relative brightness and tints are CameraEffects'; sizes scale with the focal length.
struct Ghost {
  double along;       ///< 0 at the sun, 1 at the image centre, 2 mirrored through it
  double radius_f;    ///< radius in focal lengths (9 px at the XB3's 388.4 px is 0.0232)
  double brightness;  ///< peak radiance relative to the other ghosts
  std::array<float, 3> tint;
};
constexpr std::array<Ghost, 6> kGhosts{{{0.45, 9 / 388.4, 1.0, {0.6f, 1.0f, 0.6f}},
                                        {0.8, 22 / 388.4, 0.5, {1.0f, 0.6f, 0.3f}},
                                        {1.25, 14 / 388.4, 0.8, {0.5f, 0.7f, 1.0f}},
                                        {1.6, 34 / 388.4, 0.35, {1.0f, 0.9f, 0.5f}},
                                        {1.9, 11 / 388.4, 0.9, {0.9f, 0.5f, 1.0f}},
                                        {2.3, 48 / 388.4, 0.25, {0.6f, 0.9f, 1.0f}}}};

}  // namespace

void RadiometricCamera::Config::Validate() const {
  // Lens.
  const Optics& o = optics;
  Require(o.max_off_axis_deg > 0 && o.max_off_axis_deg <= 180, "optics.max_off_axis_deg",
          "in (0, 180] degrees");
  Require(In(o.core_fraction, 0, 1), "optics.core_fraction", "in [0, 1]");
  Require(o.core_radius_deg > 0 && o.core_radius_deg <= 5, "optics.core_radius_deg",
          "in (0, 5] degrees");
  Require(In(o.halo_fraction, 0, 1), "optics.halo_fraction", "in [0, 1]");
  Require(o.halo_radius_deg > 0 && o.halo_radius_deg <= 45, "optics.halo_radius_deg",
          "in (0, 45] degrees");
  Require(In(o.veil_fraction, 0, 1), "optics.veil_fraction", "in [0, 1]");
  Require(In(o.ghost_fraction, 0, 1), "optics.ghost_fraction", "in [0, 1]");
  Require(o.core_fraction + o.halo_fraction + o.veil_fraction + o.ghost_fraction <= 1.0,
          "optics.core_fraction + halo_fraction + veil_fraction + ghost_fraction", "at most 1");

  // Exposure.
  const Exposure& x = exposure;
  Require(x.target > 0 && x.target < 1, "exposure.target", "in (0, 1)");
  Require(x.min_time_s > 0 && x.min_time_s <= x.max_time_s, "exposure.min_time_s",
          "in (0, max_time_s] s");
  Require(x.max_time_s <= 1.0, "exposure.max_time_s", "in [min_time_s, 1] s");
  Require(x.min_gain >= 1 && x.min_gain <= x.max_gain, "exposure.min_gain", "in [1, max_gain]");
  Require(x.max_gain <= 1000, "exposure.max_gain", "in [min_gain, 1000]");
  Require(In(x.time_constant_s, 0, 100), "exposure.time_constant_s", "in [0, 100] s");
  if (!x.automatic) {
    Require(In(x.manual_time_s, x.min_time_s, x.max_time_s), "exposure.manual_time_s",
            "in [min_time_s, max_time_s] s");
    Require(In(x.manual_gain, x.min_gain, x.max_gain), "exposure.manual_gain",
            "in [min_gain, max_gain]");
  }

  // Sensor and response.
  const Sensor& s = sensor;
  Require(s.sensitivity_e_per_nit_s > 0 && s.sensitivity_e_per_nit_s <= 1e9,
          "sensor.sensitivity_e_per_nit_s", "in (0, 1e9] electrons per (cd/m^2 s)");
  Require(In(s.full_well_e, 10, 1e7), "sensor.full_well_e", "in [10, 1e7] electrons");
  Require(In(s.read_noise_e, 0, 1000), "sensor.read_noise_e", "in [0, 1000] electrons");
  Require(In(s.adc_noise_dn, 0, 100), "sensor.adc_noise_dn", "in [0, 100] counts");
  Require(In(response_exponent, 0.1, 1), "response_exponent", "in [0.1, 1]");
}

RadiometricCamera::RadiometricCamera(const Config& config, const robot::StereoRig& rig)
    : config_(config),
      width_(rig.width()),
      height_(rig.height()),
      focal_px_(rig.fu()),
      cu_(rig.cu()),
      cv_(rig.cv()) {
  config_.Validate();

  // Natural vignetting: cos^4 of the angle between each pixel's ray and the optical axis.
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  vignette_.assign(pixels, 1.0f);
  if (config_.optics.vignetting) {
    const double f2 = focal_px_ * focal_px_;
    for (int row = 0; row < height_; ++row) {
      for (int col = 0; col < width_; ++col) {
        const double r2 = (col - cu_) * (col - cu_) + (row - cv_) * (row - cv_);
        const double cos2 = f2 / (f2 + r2);
        vignette_[static_cast<std::size_t>(row) * width_ + col] = static_cast<float>(cos2 * cos2);
      }
    }
  }

  // Response curve: the lowest signal of each 8-bit code (round(255 signal^exponent)), and the
  // code at the start of each cell of float bits, so that a sample takes one lookup and one
  // comparison.
  const double inverse = 1.0 / config_.response_exponent;
  code_threshold_[0] = -std::numeric_limits<float>::infinity();
  for (int n = 1; n <= 255; ++n) {
    code_threshold_[n] = static_cast<float>(std::pow((n - 0.5) / 255.0, inverse));
  }
  code_threshold_[256] = std::numeric_limits<float>::infinity();
  const std::uint32_t cells = (std::bit_cast<std::uint32_t>(1.0f) >> kCodeShift) + 1;
  code_of_bits_.resize(cells);
  int code = 0;
  for (std::uint32_t i = 0; i < cells; ++i) {
    const float low = std::bit_cast<float>(i << kCodeShift);
    while (code < 255 && low >= code_threshold_[code + 1]) ++code;
    code_of_bits_[i] = static_cast<std::uint8_t>(code);
  }

  // Standard normal quantiles of 4096 equiprobable cells, scaled to unit variance.
  const int normal_cells = 1 << kNormalBits;
  normal_table_.resize(normal_cells);
  double sum2 = 0.0;
  for (int i = 0; i < normal_cells; ++i) {
    const double z = NormalQuantile((i + 0.5) / normal_cells);
    normal_table_[i] = static_cast<float>(z);
    sum2 += z * z;
  }
  const float unit = static_cast<float>(1.0 / std::sqrt(sum2 / normal_cells));
  for (float& z : normal_table_) z *= unit;

  Reset();
}

void RadiometricCamera::Reset() {
  // Two streams from one seed: the right eye's seed is the left's, mixed.
  const std::uint64_t seed = config_.sensor.seed;
  rng_[0].seed(seed);
  rng_[1].seed(Mix64(seed));

  // No exposure history.
  const Exposure& x = config_.exposure;
  exposure_time_s_ = x.automatic ? x.min_time_s : x.manual_time_s;
  gain_ = x.automatic ? x.min_gain : x.manual_gain;
  log_exposure_product_ = std::log(exposure_time_s_ * gain_);
  last_t_ns_.reset();
}

void RadiometricCamera::BuildFlareField(double u, double v, const std::array<double, 3>& strength) {
  const Optics& o = config_.optics;
  const double f2 = focal_px_ * focal_px_;
  flare_field_.assign(static_cast<std::size_t>(width_) * height_ * 3, 0.0f);

  // Core, halo and veil per lux of the sun, cd/m^2: two Moffat profiles normalised over the image
  // plane ((beta - 1) / (pi alpha^2)) carrying their fraction of E f^2, and a uniform F E / pi.
  const double core_px = focal_px_ * std::tan(o.core_radius_deg * std::numbers::pi / 180.0);
  const double halo_px = focal_px_ * std::tan(o.halo_radius_deg * std::numbers::pi / 180.0);
  const float core_peak =
      static_cast<float>(o.core_fraction * f2 / (std::numbers::pi * core_px * core_px));
  const float halo_peak =
      static_cast<float>(o.halo_fraction * f2 / (2.0 * std::numbers::pi * halo_px * halo_px));
  const float veil = static_cast<float>(o.veil_fraction / std::numbers::pi);
  const float inv_core2 = static_cast<float>(1.0 / (core_px * core_px));
  const float inv_halo2 = static_cast<float>(1.0 / (halo_px * halo_px));
  const std::array<float, 3> s{static_cast<float>(strength[0]), static_cast<float>(strength[1]),
                               static_cast<float>(strength[2])};
  const float su = static_cast<float>(u);
  for (int row = 0; row < height_; ++row) {
    const float dy = static_cast<float>(row - v);
    float* out = flare_field_.data() + static_cast<std::size_t>(row) * width_ * 3;
    for (int col = 0; col < width_; ++col) {
      const float dx = static_cast<float>(col) - su;
      const float r2 = dx * dx + dy * dy;
      const float qc = 1.0f + r2 * inv_core2;
      const float qh = 1.0f + r2 * inv_halo2;
      const float base = veil + core_peak / (qc * qc) + halo_peak / (qh * std::sqrt(qh));
      out[3 * col] = base * s[0];
      out[3 * col + 1] = base * s[1];
      out[3 * col + 2] = base * s[2];
    }
  }

  // Ghosts along the line from the sun through the image centre: each carries a share of
  // ghost_fraction in proportion to brightness x area, so their peaks keep CameraEffects' ratios.
  double weight_sum = 0.0;
  for (const Ghost& ghost : kGhosts) {
    const double radius = ghost.radius_f * focal_px_;
    weight_sum += ghost.brightness * radius * radius;
  }
  const double per_brightness = o.ghost_fraction * f2 / (SoftDiscArea() * weight_sum);
  for (const Ghost& ghost : kGhosts) {
    const double gu = u + ghost.along * (cu_ - u);
    const double gv = v + ghost.along * (cv_ - v);
    const double radius = ghost.radius_f * focal_px_;
    const double ramp = (1.0 - kGhostInner) * radius;
    const double peak = per_brightness * ghost.brightness;
    const int row0 = std::max(0, static_cast<int>(std::floor(gv - radius)));
    const int row1 = std::min(height_ - 1, static_cast<int>(std::ceil(gv + radius)));
    const int col0 = std::max(0, static_cast<int>(std::floor(gu - radius)));
    const int col1 = std::min(width_ - 1, static_cast<int>(std::ceil(gu + radius)));
    for (int row = row0; row <= row1; ++row) {
      float* p = flare_field_.data() + (static_cast<std::size_t>(row) * width_ + col0) * 3;
      for (int col = col0; col <= col1; ++col, p += 3) {
        const double d = std::hypot(col - gu, row - gv);
        const double w = peak * std::clamp((radius - d) / ramp, 0.0, 1.0);
        for (int k = 0; k < 3; ++k) p[k] += static_cast<float>(w * ghost.tint[k] * strength[k]);
      }
    }
  }
  flare_key_ = {u, v, strength[0], strength[1], strength[2]};
  flare_field_valid_ = true;
}

void RadiometricCamera::AddFlare(const SunInEye& sun, std::vector<float>& light) {
  // The sun's light through the lens, fading off axis; nothing when hidden or too far off axis.
  const Optics& o = config_.optics;
  if (!o.flare || !sun.visible || !(sun.off_axis_deg < o.max_off_axis_deg)) return;
  const double fade = 1.0 - SmoothStep(0.0, o.max_off_axis_deg, sun.off_axis_deg);
  std::array<double, 3> strength{};
  for (int k = 0; k < 3; ++k) {
    strength[k] = std::max(0.0, static_cast<double>(sun.illuminance_lux[k])) * fade;
  }
  if (strength[0] <= 0 && strength[1] <= 0 && strength[2] <= 0) return;

  // The field is kept for the same sun pixel and strength: both eyes of a rectified rig see the
  // sun at the same pixel, and so do frames while the vehicle stands still.
  const std::array<double, 5> key{sun.u, sun.v, strength[0], strength[1], strength[2]};
  if (!flare_field_valid_ || key != flare_key_) BuildFlareField(sun.u, sun.v, strength);
  const float* field = flare_field_.data();
  float* out = light.data();
  for (std::size_t i = 0; i < light.size(); ++i) out[i] += field[i];
}

double RadiometricCamera::WantedExposureProduct() {
  // Samples: every 4th pixel of every 4th row of the lower two thirds of both eyes, each the mean
  // of its three channels (cd/m^2 on the sensor).
  metering_.clear();
  for (const std::vector<float>& light : light_) {
    for (int row = height_ / 3; row < height_; row += 4) {
      const float* p = light.data() + static_cast<std::size_t>(row) * width_ * 3;
      for (int col = 2; col < width_; col += 4) {
        metering_.push_back((p[3 * col] + p[3 * col + 1] + p[3 * col + 2]) / 3.0f);
      }
    }
  }
  std::sort(metering_.begin(), metering_.end());

  // The signal per cd/m^2, k, with mean(min(1, k m_i)) = target: with the j darkest samples
  // unclipped, k = (target N - (N - j)) / (sum of those j); the largest j whose j-th darkest
  // sample stays unclipped at that k is the answer (the mean is continuous and increasing in k).
  const std::size_t n = metering_.size();
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + metering_[i];
  const double target = config_.exposure.target;
  const double per_signal = config_.sensor.full_well_e / config_.sensor.sensitivity_e_per_nit_s;
  for (std::size_t j = n; j >= 1; --j) {
    const double need = target * static_cast<double>(n) - static_cast<double>(n - j);
    if (need <= 0.0 || prefix[j] <= 0.0) break;
    const double k = need / prefix[j];
    if (k * metering_[j - 1] <= 1.0) return k * per_signal;
  }
  // Too dark for the target at any exposure (or no light at all).
  return std::numeric_limits<double>::infinity();
}

void RadiometricCamera::SetExposure(double wanted_product_s, std::int64_t t_ns) {
  // Follow the wanted exposure product (time x gain) in log space with the lag, within limits.
  const Exposure& x = config_.exposure;
  const double lowest = x.min_time_s * x.min_gain;
  const double highest = x.max_time_s * x.max_gain;
  const double wanted_log = std::log(std::clamp(wanted_product_s, lowest, highest));
  const bool jump = !last_t_ns_ || t_ns <= *last_t_ns_ || x.time_constant_s <= 0.0;
  if (jump) {
    log_exposure_product_ = wanted_log;
  } else {
    const double dt_s = static_cast<double>(t_ns - *last_t_ns_) * 1e-9;
    const double alpha = 1.0 - std::exp(-dt_s / x.time_constant_s);
    log_exposure_product_ += alpha * (wanted_log - log_exposure_product_);
  }
  last_t_ns_ = t_ns;

  // Exposure time first, then gain.
  const double product = std::exp(log_exposure_product_);
  if (product <= x.max_time_s * x.min_gain) {
    exposure_time_s_ = std::clamp(product / x.min_gain, x.min_time_s, x.max_time_s);
    gain_ = x.min_gain;
  } else {
    exposure_time_s_ = x.max_time_s;
    gain_ = std::clamp(product / x.max_time_s, x.min_gain, x.max_gain);
  }
}

void RadiometricCamera::Expose(std::vector<float>& light, std::mt19937_64& rng,
                               robot::RgbImage& image) {
  const Sensor& sn = config_.sensor;
  const std::size_t count = light.size();

  // Mean electrons per sample.
  const float electrons_per_nit = static_cast<float>(exposure_time_s_ * sn.sensitivity_e_per_nit_s);
  float* mean = light.data();
  for (std::size_t i = 0; i < count; ++i) mean[i] *= electrons_per_nit;

  // Noisy electrons: shot noise (Gaussian, variance = mean) and the floor of read noise and the
  // ADC's noise referred to the sensor (ADC counts / gain); one normal draw per sample, five
  // 12-bit table indices from each 64-bit draw.
  signal_.resize(count);
  float* signal = signal_.data();
  if (sn.noise) {
    normals_.resize(count);
    FillNormals(rng, normal_table_, kNormalBits, count, normals_);
    const double adc_e = sn.adc_noise_dn / 255.0 * sn.full_well_e / gain_;
    const float floor_variance =
        static_cast<float>(sn.read_noise_e * sn.read_noise_e + adc_e * adc_e);
    const float* z = normals_.data();
    for (std::size_t j = 0; j < count; ++j) {
      signal[j] = mean[j] + std::sqrt(mean[j] + floor_variance) * z[j];
    }

    // Few electrons: exact Poisson shot noise by inversion of its CDF, one uniform draw each
    // (none where no light falls), plus the same floor noise.
    const float floor_sd = std::sqrt(floor_variance);
    for (std::size_t j = 0; j < count; ++j) {
      if (!(mean[j] < kPoissonBelowE)) continue;
      if (mean[j] <= 0.0f) {
        signal[j] = floor_sd * z[j];
        continue;
      }
      const double lambda = mean[j];
      const double uniform = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      double p = std::exp(-lambda);
      double cdf = p;
      int electrons = 0;
      while (uniform > cdf && electrons < 100) {
        ++electrons;
        p *= lambda / electrons;
        cdf += p;
      }
      signal[j] = static_cast<float>(electrons) + floor_sd * z[j];
    }
  } else {
    std::copy(mean, mean + count, signal);
  }

  // Full well, gain (full scale = full well at unit gain), full scale, then the response curve
  // to 8 bits.
  const float full_well = static_cast<float>(sn.full_well_e);
  const float per_electron = static_cast<float>(gain_ / sn.full_well_e);
  std::uint8_t* out = image.pixels.data();
  for (std::size_t j = 0; j < count; ++j) {
    const float s = std::min(1.0f, std::max(0.0f, std::min(signal[j], full_well) * per_electron));
    int code = code_of_bits_[std::bit_cast<std::uint32_t>(s) >> kCodeShift];
    code += s >= code_threshold_[code + 1] ? 1 : 0;
    out[j] = static_cast<std::uint8_t>(code);
  }
}

robot::StereoFrame RadiometricCamera::Capture(const RadianceFrame& radiance,
                                              const std::array<SunInEye, 2>& sun) {
  const std::array<const RadianceImage*, 2> eyes{&radiance.left, &radiance.right};
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  for (const RadianceImage* eye : eyes) {
    VTRB_CHECK(eye->width == width_ && eye->height == height_ && eye->rgb.size() == pixels * 3);
  }

  // Light on the sensor, cd/m^2: the radiance through the vignetting (negative or NaN radiance
  // reads as none), plus the sun's flare.
  for (int e = 0; e < 2; ++e) {
    std::vector<float>& light = light_[e];
    light.resize(pixels * 3);
    const float* in = eyes[e]->rgb.data();
    const float* vignette = vignette_.data();
    for (std::size_t i = 0; i < pixels; ++i) {
      for (int k = 0; k < 3; ++k) light[3 * i + k] = std::max(0.0f, in[3 * i + k]) * vignette[i];
    }
    AddFlare(sun[e], light);
  }

  // Exposure for both eyes: metered from this frame's light, or fixed.
  const Exposure& x = config_.exposure;
  if (x.automatic) {
    SetExposure(WantedExposureProduct(), radiance.t_ns);
  } else {
    exposure_time_s_ = x.manual_time_s;
    gain_ = x.manual_gain;
    log_exposure_product_ = std::log(exposure_time_s_ * gain_);
    last_t_ns_ = radiance.t_ns;
  }

  // Sensor and response per eye, each from its own noise stream.
  robot::StereoFrame frame;
  frame.t_ns = radiance.t_ns;
  frame.left = robot::RgbImage(width_, height_);
  frame.right = robot::RgbImage(width_, height_);
  frame.left_depth = radiance.left_depth;
  Expose(light_[0], rng_[0], frame.left);
  Expose(light_[1], rng_[1], frame.right);
  return frame;
}

}  // namespace vtrb::sim
