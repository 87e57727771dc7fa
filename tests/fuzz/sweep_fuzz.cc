// libFuzzer target: vtrb::scenarios::LoadSweep on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "scenarios/sweep.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "sweep.yaml", [](const std::filesystem::path& file) {
    vtrb::scenarios::LoadSweep(file);
  });
}
