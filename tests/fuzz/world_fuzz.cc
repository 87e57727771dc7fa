// libFuzzer target: vtrb::scenes::LoadWorldDescription on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "scenes/world.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "world.yaml", [](const std::filesystem::path& file) {
    vtrb::scenes::LoadWorldDescription(file);
  });
}
