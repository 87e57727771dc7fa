// libFuzzer target: teach.json of a teach folder, on arbitrary bytes. The loader (LoadTaught in
// scenarios/runner.cc) is not public, so the target reaches it through vtrb::scenarios::
// RunScenario with the folder as its shared teach folder, which rethrows the loader's input
// errors. The scenario is the one the corpus's teach.json files were taught with (kScenario; its
// settings must match theirs for a file to get past the header); the folder's map.vtrbmap is a
// fixed one of as many teach vertices as their keyframes, with a few random ORB features each.
// A teach it accepts drives the repeat for one frame only: the repeat's corridor is 0 m, and the
// repeat's first progress report stops the run.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "localization/map/pose_graph.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

namespace fs = std::filesystem;
using vtrb::localization::PoseGraph;

/// The scenario of the corpus (tests/fuzz/README.md: how its files were made).
constexpr const char* kScenario =
    "name: tiny\nworld: proving_ground\nteach: \"2021-08-03 12:00\"\n"
    "repeats: {datetimes: [\"2021-08-03 12:00\"]}\nroute: {from_m: 0, length_m: 3}\n"
    "features: orb\ncamera_rate_hz: 5\nimages_per_repeat: 0\n";
constexpr int kKeyframes = 9;  // those of the corpus's teach

/// The folder LoadInput writes the input to (fuzz_input.h), the teach folder.
fs::path TeachDir() {
  return fs::temp_directory_path() / ("vtrbench_fuzz_" + std::to_string(::getpid()));
}

/// A teach run of kKeyframes vertices 0.35 m apart, each with 20 random ORB features.
PoseGraph FixedMap() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> uniform(0.0f, 300.0f);
  PoseGraph map;
  for (int i = 0; i < kKeyframes; ++i) {
    vtrb::localization::StereoFeatures features;
    features.features.kind = "orb";
    for (int k = 0; k < 20; ++k) {
      features.features.keypoints.emplace_back(uniform(rng), uniform(rng));
      features.features.scores.push_back(uniform(rng));
      features.landmarks_vehicle.emplace_back(2.0 + 0.1 * uniform(rng), 0.01 * uniform(rng) - 1.5,
                                              0.005 * uniform(rng));
    }
    features.features.descriptors.create(20, 32, CV_8U);
    cv::randu(features.features.descriptors, 0, 255);
    map.AddKeyframe(PoseGraph::kTeachRun, 200'000'000LL * i, std::move(features),
                    vtrb::PlanarPose(i == 0 ? 0.0 : 0.35, 0.0, 0.0));
  }
  return map;
}

/// The scenario, with the fields no teach depends on set for a short run.
vtrb::scenarios::Scenario FuzzScenario() {
  fs::create_directories(TeachDir());
  const fs::path file = TeachDir() / "scenario.yaml";
  std::ofstream(file) << kScenario;
  vtrb::scenarios::Scenario scenario = vtrb::scenarios::LoadScenario(file);
  scenario.corridor_m = 0.0;  // the repeat leaves it at its first frame
  return scenario;
}

/// Thrown by the progress report to end a run before it drives on.
struct Stop {};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const vtrb::scenarios::Scenario scenario = FuzzScenario();
  static const bool map_saved = [] {
    vtrb::localization::SavePoseGraph(FixedMap(), TeachDir() / "map.vtrbmap");
    return true;
  }();
  (void)map_saved;
  return vtrb::fuzz::LoadInput(data, size, "teach.json", [](const fs::path& file) {
    vtrb::scenarios::RunOptions options;
    options.out = file.parent_path() / "out";
    options.teach_dir = file.parent_path();
    // Neither a teach to drive (none: a teach.json is there) nor a repeat past its first frame.
    options.progress = [](double, const std::string& status) {
      if (status == "teach" || status.rfind("repeat ", 0) == 0) throw Stop();
    };
    fs::remove_all(options.out);  // each input's run starts afresh
    try {
      vtrb::scenarios::RunScenario(scenario, options);
    } catch (const Stop&) {
      // Stopped on purpose.
    }
  });
}
