// libFuzzer target: vtrb::localization::learned::ReadTorchStateDict on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "localization/learned/torch_pickle.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "state_dict.pth", [](const std::filesystem::path& file) {
    vtrb::localization::learned::ReadTorchStateDict(file);
  });
}
