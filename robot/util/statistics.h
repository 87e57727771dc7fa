#pragma once

#include <algorithm>
#include <vector>

namespace vtrb {

/// The median of `values`: the middle one, or the mean of the two middle ones when their number
/// is even; 0 when there are none.
template <typename T>
double Median(std::vector<T> values) {
  if (values.empty()) return 0.0;
  const auto n = values.size();
  const auto upper = values.begin() + n / 2;
  std::nth_element(values.begin(), upper, values.end());
  if (n % 2 == 1) return static_cast<double>(*upper);
  const auto lower = std::max_element(values.begin(), upper);
  return 0.5 * (static_cast<double>(*lower) + static_cast<double>(*upper));
}

}  // namespace vtrb
