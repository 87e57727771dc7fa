#pragma once

#include <cmath>
#include <numbers>

namespace vtrb {

/// `angle` (radians) wrapped to (-pi, pi]: headings, their differences and turns.
inline double WrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * std::numbers::pi);  // [-pi, pi], exact
  return angle <= -std::numbers::pi ? angle + 2.0 * std::numbers::pi : angle;
}

}  // namespace vtrb
