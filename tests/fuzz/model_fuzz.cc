// libFuzzer target: vtrb::localization::learned::LoadModel on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "localization/learned/model_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "model.pt", [](const std::filesystem::path& file) {
    vtrb::localization::learned::LoadModel(file);
  });
}
