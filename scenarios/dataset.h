#pragma once
// `vtrbench dataset`: training data for learned features from the simulator.
//
// Each run is one world at one condition (local date-time, headlights, fog). A run walks the
// world's route (or the part of it the config names) at vertex spacing; at each vertex the
// vehicle is placed kinematically (World::PlaceVehicle, which lets it settle on the ground) at a
// smooth, seeded lateral offset from the route and a small heading jitter, its ground-truth pose
// is read, and the stereo pair is rendered under the run's lighting, whose clock advances with the
// distance at `speed_mps` as a drive's would, then put through the camera effects (flare,
// exposure, noise seeded per run). The disparity is the left eye's ground-truth depth's, exact
// where SGBM's would be missing or wrong (night, fog, flare, bare texture). Pairs join frames of
// different runs of the same world within `max_vertex_offset` vertices, as VT&R's pose graph pairs
// did.
//
// The images, ground truth and pairs are written in the training data's format, which
// localization/learned/dataset.h owns and documents. A run into an existing DIR first removes
// dataset.json, then regenerates everything (no resume). Same config = byte-identical CSVs and
// PNGs.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scenes/route.h"
#include "sim/renderer_kind.h"
#include "sim/sun.h"

namespace vtrb::robot {
struct DepthImage;
class StereoRig;
}  // namespace vtrb::robot

namespace cv {
class Mat;
}

namespace vtrb::scenarios {

/// One lighting condition a dataset drives every world at.
struct DatasetCondition {
  std::string datetime;                     ///< local "YYYY-MM-DD HH:MM"
  std::string headlights = "auto";          ///< auto (below -6 deg sun elevation), on or off
  std::optional<double> fog_density_per_m;  ///< fixed fog; unset: the pre-dawn fog rule
};

/// A world of a dataset and the part of its route driven.
struct DatasetWorld {
  std::string world;              ///< shipped world name or world YAML file
  scenes::RoutePartConfig route;  ///< the part of the world's route driven
};

/// A dataset description, as read from YAML: what `vtrbench dataset` generates.
struct DatasetConfig {
  std::string name;
  sim::GeoLocation place{43.7822, -79.4661, -4.0};
  std::vector<DatasetWorld> worlds;
  std::vector<DatasetCondition> conditions;  ///< each world is driven once per condition
  bool allow_test_worlds = false;            ///< the test worlds are refused unless true
  double vertex_spacing_m = 0.5;
  double speed_mps = 1.0;               ///< how fast the lighting clock runs along the route, m/s
  double max_lateral_offset_m = 0.4;    ///< amplitude of the smooth lateral offset from the route
  double max_heading_jitter_deg = 3.0;  ///< amplitude of the smooth heading jitter
  double settle_s = 0.5;                ///< physics time the vehicle settles at each vertex
  bool camera_effects = true;           ///< flare and sensor noise
  sim::RendererKind renderer = sim::kDefaultRenderer;  ///< which renderer makes the images
  int train_pairs = 10000;
  int validation_pairs = 2000;
  int max_vertex_offset = 3;  ///< target vertex within +-this of the source's
  /// Spatial split: route blocks of `validation_block_m`; every `validation_every`-th block (the
  /// last of each group) is validation; frames within `validation_guard_m` of a border between
  /// train and validation blocks are in no pair.
  double validation_block_m = 20.0;
  int validation_every = 5;
  double validation_guard_m = 2.0;
  std::uint64_t seed = 1;  ///< offsets, jitter, camera noise and pair sampling
  std::string yaml_text;   ///< the file as read (echoed into dataset.json)
};

/// Reads a dataset file. Bad input throws vtrb::InputError with file:line:col and the field.
DatasetConfig LoadDatasetConfig(const std::filesystem::path& file);

/// What a generation did.
struct DatasetResult {
  int frames = 0;
  int train_pairs = 0;
  int validation_pairs = 0;
  double wall_s = 0.0;
  double mean_frame_ms = 0.0;  ///< per frame: placement, render, effects, PNG writing
  std::uintmax_t bytes = 0;    ///< on disk under out/ when done
};

/// Generates the dataset into `out` (format above). `progress` (may be empty) gets the fraction
/// done and a status line.
DatasetResult GenerateDataset(const DatasetConfig& dataset, const std::filesystem::path& out,
                              const std::function<void(double, const std::string&)>& progress);

/// The left eye's disparity (CV_32F, pixels) of its ground-truth depth: fu b / z, 0 where z is
/// outside SGBM's range of depths (the sky is +infinity).
cv::Mat DisparityOfDepth(const robot::DepthImage& depth, const robot::StereoRig& rig);

}  // namespace vtrb::scenarios
