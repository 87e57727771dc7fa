#pragma once

#include <map>
#include <string>

#include "localization/features/learned_options.h"
#include "sim/stereo_camera.h"
#include "sim/world.h"

namespace vtrb::scenarios {

/// What `vtrbench bench` measures.
struct BenchRequest {
  std::string scene = "proving_ground";
  std::string features = "sift";  ///< extractor of the feature stages (localization::kFeatureKinds)
  int max_features = 1000;        ///< the strongest keypoints kept, 1 to 10000
  std::filesystem::path model;    ///< the feature model (FeatureExtractorConfig::model)
  /// The learned network's options (FeatureExtractorConfig::learned); the white balance is a
  /// scenario's default.
  localization::LearnedOptions learned;
  int width = 512;
  int height = 384;
  int frames = 30;  ///< stereo pairs rendered while driving along the route
  sim::RendererKind renderer = sim::kDefaultRenderer;
  std::filesystem::path work_dir;  ///< where the world is generated
};

/// Median wall-clock milliseconds per stage on this machine (render_ms: one stereo pair with sun
/// shadows, at noon, while driving, by the requested renderer; effects_ms: the lighting update,
/// the sun's place and occlusion and the camera stage per stereo pair at noon; stereo_ms: SGBM
/// disparity; extract_ms: features of the left image; match_ms: descriptor matching against the
/// previous frame; ransac_ms: RANSAC + SVD on the matched landmarks; control_ms: the MPC
/// tracker's command from the local path), and physics_steps_per_s (Grizzly driving on the
/// ground). Throws vtrb::InputError for an unknown or not yet built feature kind, or max_features
/// out of range.
std::map<std::string, double> RunBench(const BenchRequest& request);

}  // namespace vtrb::scenarios
