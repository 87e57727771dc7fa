#pragma once
// The on-disk format of the training data, version 2 (version 1 held SGBM disparity). This module
// owns it: `vtrbench dataset` (scenarios/dataset.h) writes it with the names and codecs below, and
// the trainer reads it with LoadDataset.
//
//   DIR/dataset.json   {"format": "vtrbench-dataset", "version": 2, "name": .., "width": 512,
//                       "height": 384,
//                       "rig": {"fu", "fv", "cu", "cv", "baseline_m",
//                               "T_vehicle_left": [16 numbers, row-major 4x4]},
//                       "disparity_scale": 16, "vertex_spacing_m": ..,
//                       "frames": N, "train_pairs": n, "validation_pairs": m,
//                       "runs": [{"run", "world", "datetime": "YYYY-MM-DDTHH:MM",
//                                 "fog_density_per_m", "headlights", "sun_elevation_deg",
//                                 "frames", "first_frame"}, ...],
//                       "config": the dataset YAML file's text}
//                      (fog, headlights and sun elevation as in effect at the run's start)
//   DIR/frames.csv     frame,run,world,datetime,vertex,route_m,x,y,z,qw,qx,qy,qz
//                      T_world_vehicle (ground truth) of frames 0..N-1; datetime is the frame's
//                      local time "YYYY-MM-DDTHH:MM:SS"; route_m is the distance along the world's
//                      whole route; vertex is the index along the run's route part (the same
//                      index is the same place in every run of a world)
//   DIR/frames/NNNNNN_left.png       8-bit RGB left image after the camera effects
//   DIR/frames/NNNNNN_disparity.png  16-bit grey: round(disparity_px * 16), 0 = invalid
//                                    (sky, nearer than 0.1 m, farther than 400 m), from
//                                    the rendered depth z: fu b / z
//   DIR/pairs_train.csv, DIR/pairs_validation.csv
//                      source,target,x,y,z,qw,qx,qy,qz = T_target_source, the pose of the source
//                      vehicle frame in the target vehicle frame (p_target = T_target_source *
//                      p_source; metres)
//
// Every file is written to a temporary name and renamed; dataset.json is written last, so its
// presence means the dataset is complete. No LibTorch here.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "robot/pose.h"

namespace cv {
class Mat;
}

namespace vtrb::localization::learned {

/// dataset.json's "format" and "version".
inline constexpr char kDatasetFormat[] = "vtrbench-dataset";
inline constexpr int kDatasetVersion = 2;
/// Disparity PNG value per pixel of disparity.
inline constexpr int kDisparityScale = 16;

/// DIR/frames/NNNNNN_left.png and DIR/frames/NNNNNN_disparity.png of frame `frame`.
std::filesystem::path LeftImagePath(const std::filesystem::path& directory, int frame);
std::filesystem::path DisparityImagePath(const std::filesystem::path& directory, int frame);

/// Writes a disparity map (CV_32F, pixels, <= 0 invalid) as the dataset's 16-bit one-channel PNG
/// of round(16 d), 0 where invalid; atomically. Throws std::runtime_error naming the path.
void WriteDisparityPng(const std::filesystem::path& path, const cv::Mat& disparity);
/// Reads a dataset disparity PNG back into CV_32F pixels (0 where invalid). Throws
/// std::runtime_error naming the path when it is not a 16-bit one-channel PNG.
cv::Mat ReadDisparityPng(const std::filesystem::path& path);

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
  double disparity_scale = kDisparityScale;  ///< disparity PNG value per pixel of disparity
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
