#pragma once
// One fuzz input as a file, for loaders that take a path. A loader may reject the input only with
// vtrb::InputError (exit 2 in the CLI, with a line naming the file); any other exception escapes
// to libFuzzer and counts as a crash, as do sanitizer reports and hangs.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "robot/util/input_error.h"

namespace vtrb::fuzz {

/// Writes the input to a file named `name` in a folder of this process's own, calls
/// `load(path)`, and accepts an InputError that names the file.
template <typename Load>
int LoadInput(const std::uint8_t* data, std::size_t size, const std::string& name, Load load) {
  static const std::filesystem::path dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("vtrbench_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path file = dir / name;
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    load(file);
  } catch (const InputError& e) {
    // The error is one line, and names the file it is about.
    const std::string what = e.what();
    if (what.find(file.string()) == std::string::npos || what.find('\n') != std::string::npos) {
      throw std::logic_error("input error not one line naming the file: " + what);
    }
  }
  return 0;
}

}  // namespace vtrb::fuzz
