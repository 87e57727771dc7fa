#pragma once
// A folder of its own for a test's files.

#include <filesystem>
#include <string>

namespace vtrb::testing {

/// The folder vtrbench_tests/NAME in the system's temporary folder, emptied: removed with what it
/// holds when it exists, then created.
inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "vtrbench_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vtrb::testing
