#include "controller/speed_profile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::controller {
namespace {

void Require(bool ok, const char* who, const std::string& field, const char* allowed) {
  if (!ok) throw InputError(std::string(who) + ": field '" + field + "' must be " + allowed);
}

}  // namespace

void SpeedScheduleConfig::Validate(const char* who) const {
  Require(max_speed_mps > 0 && max_speed_mps <= 5, who, "speed.max_speed_mps", "in (0, 5] m/s");
  Require(speeds_mps.size() == curvature_bounds_per_m.size() + 1, who, "speed.speeds_mps",
          "one entry longer than speed.curvature_bounds_per_m");
  for (size_t i = 0; i < curvature_bounds_per_m.size(); ++i) {
    const double bound = curvature_bounds_per_m[i];
    Require(bound > 0 && (i == 0 || bound > curvature_bounds_per_m[i - 1]), who,
            "speed.curvature_bounds_per_m", "positive and ascending (1/m)");
  }
  for (double v : speeds_mps) {
    Require(v > 0 && v <= 5, who, "speed.speeds_mps", "each in (0, 5] m/s");
  }
  Require(preview_m >= 0 && preview_m <= 20, who, "speed.preview_m", "in [0, 20] m");
  Require(planned_decel_mps2 > 0 && planned_decel_mps2 <= 10, who, "speed.planned_decel_mps2",
          "in (0, 10] m/s^2");
  Require(stop_tolerance_m >= 0 && stop_tolerance_m <= 0.5, who, "speed.stop_tolerance_m",
          "in [0, 0.5] m");
}

double SpeedProfile::Scheduled(double curvature_per_m, const SpeedScheduleConfig& config) {
  const double k = std::abs(curvature_per_m);
  size_t i = 0;
  while (i < config.curvature_bounds_per_m.size() && k > config.curvature_bounds_per_m[i]) ++i;
  return std::min(config.max_speed_mps, config.speeds_mps[i]);
}

SpeedProfile::SpeedProfile(const LocalPathGeometry& geometry, const SpeedScheduleConfig& config)
    : config_(config), end_s_m_(geometry.path().distance_to_end_m) {
  const std::vector<PathPoint>& pts = geometry.path().points;
  const int n = static_cast<int>(pts.size());
  s_.resize(n);
  v_.resize(n);

  // Scheduled speed at each point from the largest curvature within the preview ahead.
  for (int i = 0; i < n; ++i) {
    s_[i] = geometry.s(i);
    double k_max = 0.0;
    for (int m = i; m < n && geometry.s(m) <= s_[i] + config.preview_m; ++m) {
      k_max = std::max(k_max, std::abs(pts[m].curvature_per_m));
    }
    v_[i] = Scheduled(k_max, config);
  }

  // Backwards: never ask for more than the planned deceleration.
  const double a2 = 2.0 * config.planned_decel_mps2;
  for (int i = n - 2; i >= 0; --i) {
    v_[i] = std::min(v_[i], std::sqrt(v_[i + 1] * v_[i + 1] + a2 * (s_[i + 1] - s_[i])));
  }
}

double SpeedProfile::At(double s_m) const {
  // Interpolated schedule (held beyond the points).
  double v;
  if (s_m <= s_.front()) {
    v = v_.front();
  } else if (s_m >= s_.back()) {
    v = v_.back();
  } else {
    const size_t i = std::upper_bound(s_.begin(), s_.end(), s_m) - s_.begin() - 1;
    const double w = (s_m - s_[i]) / std::max(s_[i + 1] - s_[i], 1e-12);
    v = (1.0 - w) * v_[i] + w * v_[i + 1];
  }

  // The stop curve to the end.
  const double remaining = end_s_m_ - s_m;
  if (remaining <= config_.stop_tolerance_m) return 0.0;
  return std::min(v, std::sqrt(2.0 * config_.planned_decel_mps2 * remaining));
}

}  // namespace vtrb::controller
