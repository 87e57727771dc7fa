#pragma once

#include <cstdint>
#include <string_view>

namespace vtrb {

/// The 64-bit FNV-1a hash of `bytes`: map checksums, run and teach ids.
inline std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace vtrb
