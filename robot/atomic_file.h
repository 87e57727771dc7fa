#pragma once

#include <filesystem>
#include <string_view>

namespace vtrb {

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so that a
/// reader never sees a half-written file and a killed writer leaves the previous file intact.
/// Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace vtrb
