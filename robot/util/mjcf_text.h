#pragma once

#include <sstream>
#include <string>

namespace vtrb {

/// Formats a number for an MJCF attribute: enough digits to round-trip the geometry, no trailing
/// zeros.
inline std::string MjcfNumber(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// Formats three numbers as an MJCF vector attribute ("x y z").
inline std::string MjcfVector(double x, double y, double z) {
  return MjcfNumber(x) + " " + MjcfNumber(y) + " " + MjcfNumber(z);
}

}  // namespace vtrb
