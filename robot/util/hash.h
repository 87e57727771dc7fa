#pragma once

#include <cstdint>

namespace vtrb {

/// The splitmix64 finaliser: a well-mixed 64-bit hash of `x`. The deterministic randomness of
/// generated worlds, terrain, textures and the teach driver's variation is built on it, so that
/// the same seed gives the same bytes on every platform (unlike the standard distributions).
inline std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// The top 53 bits of `h` as a double in [0, 1).
inline double UnitInterval(std::uint64_t h) {
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace vtrb
