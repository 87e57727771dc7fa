// libFuzzer target: vtrb::scenarios::LoadComparison on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "scenarios/compare.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "compare.yaml", [](const std::filesystem::path& file) {
    vtrb::scenarios::LoadComparison(file);
  });
}
