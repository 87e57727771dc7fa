#pragma once

#include <cstdint>
#include <random>

namespace vtrb::robot {

/// A yaw-rate gyro: the true yaw rate plus a constant bias, drawn once per seed, and white noise.
/// The defaults are those of a calibrated industrial MEMS gyro: a residual bias of 0.005 deg/s
/// (one sigma; 18 deg an hour) and an angle random walk of 0.01 deg/s/sqrt(Hz).
class Gyro {
 public:
  struct Config {
    double bias_sigma_radps = 8.7e-5;                 ///< sigma of the bias draw, rad/s, >= 0
    double noise_density_radps_per_sqrt_hz = 1.7e-4;  ///< white noise density, >= 0
    std::uint64_t seed = 1;                           ///< the bias and the noise
  };

  /// Throws vtrb::InputError naming the field when a value is out of range.
  explicit Gyro(const Config& config);

  /// The measured yaw rate (rad/s) over a sample of `dt_s` seconds (> 0) at `true_radps`.
  double Measure(double true_radps, double dt_s);
  double bias_radps() const { return bias_radps_; }

 private:
  Config config_;
  std::mt19937_64 rng_;
  double bias_radps_;
};

}  // namespace vtrb::robot
