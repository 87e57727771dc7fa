// libFuzzer target: vtrb::scenarios::LoadTrainConfig on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "scenarios/train_job.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "train.yaml", [](const std::filesystem::path& file) {
    vtrb::scenarios::LoadTrainConfig(file);
  });
}
