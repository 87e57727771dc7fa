#pragma once

#include <stdexcept>
#include <string>

namespace vtrb {

/// Thrown when an internal invariant is broken (a bug, not bad input).
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace vtrb

/// Always-on invariant check: throws vtrb::InvariantError naming the condition and its place.
#define VTRB_CHECK(condition)                                                               \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      throw ::vtrb::InvariantError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                   ": check failed: " #condition);                          \
    }                                                                                       \
  } while (false)
