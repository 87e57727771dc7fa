#pragma once
// Reading the training data written by `vtrbench dataset` (the format is documented in the
// README, "Training data"). No LibTorch here.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "robot/pose.h"

namespace vtrb::localization::learned {

/// One training pair: two frames and the ground-truth pose of the source vehicle frame in the
/// target's (p_target = T_target_source p_source).
struct DatasetPair {
  int source = 0;
  int target = 0;
  Pose3 T_target_source = Pose3::Identity();
};

/// The lighting of a frame, as the training's validation groups it: fog (a visibility under 1 km,
/// a density above 0.0039 per metre), night
/// (the sun below -6 deg), low sun (below 15 deg) or day.
enum class Lighting { kDay, kNight, kFog, kLowSun };
inline constexpr int kLightings = 4;
/// "day", "night", "fog" or "low_sun".
const char* LightingName(Lighting lighting);
/// The class of a frame taken with the sun at `sun_elevation_deg` in fog of `fog_density_per_m`.
Lighting LightingOf(double sun_elevation_deg, double fog_density_per_m);
/// The class of a pair against day: the other frame's when one of them is day's, day when both
/// are; none for two other conditions (night against fog, say).
std::optional<Lighting> PairLighting(Lighting source, Lighting target);

/// A dataset on disk: the camera, the frames' files and the pairs.
struct Dataset {
  std::filesystem::path directory;
  int width = 0;  ///< image size, pixels
  int height = 0;
  double fu = 0.0, fv = 0.0, cu = 0.0, cv = 0.0, baseline_m = 0.0;
  Pose3 T_vehicle_left = Pose3::Identity();
  double disparity_scale = 16.0;  ///< disparity PNG value per pixel of disparity
  int frames = 0;
  std::vector<Lighting> lighting;  ///< per frame, from its run's conditions in dataset.json
  std::vector<DatasetPair> train;
  std::vector<DatasetPair> validation;

  /// frames/NNNNNN_left.png (8-bit RGB) and frames/NNNNNN_disparity.png (16-bit).
  std::filesystem::path LeftImage(int frame) const;
  std::filesystem::path DisparityImage(int frame) const;
};

/// Reads dataset.json and the pair lists of `directory`. Throws vtrb::InputError naming the file
/// (and line) when the dataset is incomplete (no dataset.json), of another format or version, or a
/// pair names a frame outside [0, frames).
Dataset LoadDataset(const std::filesystem::path& directory);

}  // namespace vtrb::localization::learned
