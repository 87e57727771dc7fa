// libFuzzer target: vtrb::scenarios::LoadDatasetConfig on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "scenarios/dataset.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "dataset.yaml", [](const std::filesystem::path& file) {
    vtrb::scenarios::LoadDatasetConfig(file);
  });
}
