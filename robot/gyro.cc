#include "robot/gyro.h"

#include <cmath>

#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::robot {

namespace {
double CheckedBias(const Gyro::Config& config, std::mt19937_64& rng) {
  if (!(config.bias_sigma_radps >= 0.0)) {
    throw InputError("gyro: field 'bias_sigma_radps' must be >= 0");
  }
  if (!(config.noise_density_radps_per_sqrt_hz >= 0.0)) {
    throw InputError("gyro: field 'noise_density_radps_per_sqrt_hz' must be >= 0");
  }
  return config.bias_sigma_radps * std::normal_distribution<double>(0.0, 1.0)(rng);
}
}  // namespace

Gyro::Gyro(const Config& config)
    : config_(config), rng_(config.seed), bias_radps_(CheckedBias(config, rng_)) {}

double Gyro::Measure(double true_radps, double dt_s) {
  VTRB_CHECK(dt_s > 0.0);
  // White noise of density N averaged over dt has a deviation of N / sqrt(dt).
  const double sigma = config_.noise_density_radps_per_sqrt_hz / std::sqrt(dt_s);
  return true_radps + bias_radps_ + sigma * std::normal_distribution<double>(0.0, 1.0)(rng_);
}

}  // namespace vtrb::robot
