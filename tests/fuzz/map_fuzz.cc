// libFuzzer target: vtrb::localization::LoadPoseGraph on arbitrary bytes.

#include <cstddef>
#include <cstdint>

#include "localization/map/pose_graph.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vtrb::fuzz::LoadInput(data, size, "map.vtrbmap", [](const std::filesystem::path& file) {
    vtrb::localization::LoadPoseGraph(file);
  });
}
