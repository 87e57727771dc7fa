#pragma once
// Training of the learned features on a vtrbench dataset (`vtrbench dataset`). No LibTorch in this
// header: the trainer's tensors live in trainer.cc.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "robot/util/name_value.h"

namespace vtrb::localization::learned {

/// Weights and tolerances of the training losses.
struct LossConfig {
  double temperature = 0.01;     ///< of the ZNCC softmax matcher
  double keypoint_weight = 2.5;  ///< weight of the keypoint loss
  double pose_weight_x = 1.0;    ///< weights of xi's x, y and yaw in the pose loss
  double pose_weight_y = 50.0;
  double pose_weight_yaw = 10.0;
  double outlier_tolerance_m = 3.0;  ///< ground-truth planar error beyond which a match is dropped
  int min_pose_inliers = 6;          ///< pairs with fewer inliers get no pose loss
  /// Weight of the correspondence loss, an addition to the paper's losses (0 turns it off): the
  /// cross-entropy of the soft matcher's distribution at the pixel where the ground truth puts
  /// each source keypoint in the target. The simulator's exact depth and poses make that pixel
  /// known; it supervises the descriptors directly, which the keypoint loss does only through
  /// the slope of the 3D point map.
  double correspondence_weight = 0.0;
  /// Source pixels with a point drawn at random per pair (without replacement) that the
  /// correspondence loss supervises besides the keypoints: the keypoints are one per 16x16
  /// window, so a crop of 192x144 has only 108.
  int correspondence_points = 0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(temperature));
    a->Visit(VTRB_NVP(keypoint_weight));
    a->Visit(VTRB_NVP(pose_weight_x));
    a->Visit(VTRB_NVP(pose_weight_y));
    a->Visit(VTRB_NVP(pose_weight_yaw));
    a->Visit(VTRB_NVP(outlier_tolerance_m));
    a->Visit(VTRB_NVP(min_pose_inliers));
    a->Visit(VTRB_NVP(correspondence_weight));
    a->Visit(VTRB_NVP(correspondence_points));
  }
  /// Checks the ranges; throws vtrb::FieldError naming the field.
  void Validate() const;
  bool operator==(const LossConfig&) const = default;
};

/// Settings of a training run.
struct TrainerConfig {
  int width = 16;  ///< U-Net width m (descriptors of 31 m channels)
  /// 1: the network sees the images as they are; 2: shrunk to half size (4x less arithmetic in
  /// training and at inference; one keypoint per 32x32 window of the full image).
  int input_divisor = 1;
  int crop_width = 256;   ///< training crops, pixels of the network's input (multiples of 16;
  int crop_height = 192;  ///< the same window in both images of a pair unless independent_crops)
  /// Draw the target image's crop independently of the source's. The same world point then sits
  /// at different crop positions in the two images, so descriptors cannot match by where they are
  /// in the crop (zero padding lets deep encoder maps encode it) rather than by what they see.
  /// Validation crops stay centred in both images.
  bool independent_crops = false;
  int batch_size = 3;           ///< pairs per step
  double learning_rate = 1e-4;  ///< Adam
  double gradient_clip_norm = 2.0;
  int max_epochs = 100;
  int pairs_per_epoch = 0;       ///< training pairs drawn per epoch (0: all, in a seeded order)
  int validation_pairs = 0;      ///< validation pairs used (0: all)
  int patience_epochs = 50;      ///< stop after this many epochs without a better validation loss
  int pose_loss_from_epoch = 4;  ///< the pose loss is on from this epoch (1-based)
  double time_limit_min = 0.0;   ///< stop after the epoch that passes this (0: no limit)
  std::uint64_t seed = 1;        ///< crops and pair order
  std::string device = "auto";   ///< "auto" (CUDA when LibTorch has it), "cpu" or "cuda"
  int threads = 0;               ///< CPU threads (0: LibTorch's default)
  /// A model file of the same width (any input divisor) whose weights start a new run (fine
  /// tuning); empty: random initial weights. Ignored when resuming from a checkpoint.
  std::string initial_model;
  LossConfig loss;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(VTRB_NVP(width));
    a->Visit(VTRB_NVP(input_divisor));
    a->Visit(VTRB_NVP(crop_width));
    a->Visit(VTRB_NVP(crop_height));
    a->Visit(VTRB_NVP(independent_crops));
    a->Visit(VTRB_NVP(batch_size));
    a->Visit(VTRB_NVP(learning_rate));
    a->Visit(VTRB_NVP(gradient_clip_norm));
    a->Visit(VTRB_NVP(max_epochs));
    a->Visit(VTRB_NVP(pairs_per_epoch));
    a->Visit(VTRB_NVP(validation_pairs));
    a->Visit(VTRB_NVP(patience_epochs));
    a->Visit(VTRB_NVP(pose_loss_from_epoch));
    a->Visit(VTRB_NVP(time_limit_min));
    a->Visit(VTRB_NVP(seed));
    a->Visit(VTRB_NVP(device));
    a->Visit(VTRB_NVP(threads));
    a->Visit(VTRB_NVP(initial_model));
    a->Visit(VTRB_NVP(loss));
  }
  /// Checks the ranges, the loss's too; throws vtrb::FieldError naming the field.
  void Validate() const;
  bool operator==(const TrainerConfig&) const = default;
};

/// Validation figures of the pairs of one lighting against day (learned/dataset.h, Lighting).
struct LightingRecord {
  int pairs = 0;
  double translation_m = 0.0;     ///< median |t| of the SVD pose's error
  double yaw_deg = 0.0;           ///< median |yaw| of the same
  double verified_matches = 0.0;  ///< median of VerifyMatches' counts (2 px at full size)
};

/// One epoch's figures.
struct EpochRecord {
  int epoch = 0;
  double train_loss = 0.0;
  double validation_loss = 0.0;
  double validation_translation_m = 0.0;  ///< median |t| of T_estimate T_gt^-1 over validation
  double validation_yaw_deg = 0.0;        ///< median |yaw| of the same
  double validation_inliers = 0.0;        ///< median ground-truth inliers per pair
  double seconds = 0.0;                   ///< wall time of the epoch
  /// The validation loss's terms, weighted, mean over its batches.
  double validation_keypoint = 0.0;
  double validation_correspondence = 0.0;
  double validation_pose = 0.0;
  /// Mean over the validation pairs of the keypoint matches found as at inference that agree with
  /// the ground truth within the localizer's 0.15 m (CorrectKeypointMatches). A mean, not a
  /// median: pairs with a night or fog frame, often without any, are a large share.
  double validation_matches = 0.0;
  /// Median over the validation pairs of the dense matches (the paper's inference) that survive
  /// RANSAC and reproject within 2 px (of the full image) of their ground truth (VerifyMatches).
  double validation_verified_matches = 0.0;
  /// The same figures for the pairs of day against day, night, fog and low sun (PairLighting;
  /// pairs of two other conditions are in none).
  std::array<LightingRecord, 4> by_lighting{};
};

/// What a training run did.
struct TrainResult {
  int epochs_run = 0;  ///< epochs completed, including those of earlier runs resumed
  int best_epoch = 0;
  double best_validation_loss = 0.0;
  bool resumed = false;  ///< continued from out/checkpoint.pt
  /// Resumed with other loss settings than the checkpoint's: validation losses before and after
  /// are not comparable, so the best model is chosen anew from the first resumed epoch on.
  bool loss_changed = false;
  std::string initialised_from;  ///< the initial_model a new run started from (empty: none)
  bool stopped_early = false;    ///< patience ran out
  std::string device;            ///< "cpu" or "cuda"
  std::filesystem::path model;   ///< out/model.pt, the best model
};

/// Trains on the dataset in `data` and writes into `out`: checkpoint.pt after every epoch
/// (model, optimiser, history; resumed from when present), model.pt (the best by validation loss,
/// in the format of LoadModel), history.csv, validation_by_lighting.csv and loss_curve.png. Every
/// file is written atomically. `progress` gets the fraction done and a status line. Throws
/// vtrb::InputError on a bad dataset or a checkpoint of another configuration.
TrainResult Train(const TrainerConfig& config, const std::filesystem::path& data,
                  const std::filesystem::path& out,
                  const std::function<void(double, const std::string&)>& progress = {});

/// The validation figures of the model file `model` on the validation pairs of the dataset in
/// `data`, as Train's epochs compute them with `config`'s crops, batch, subset and losses (the
/// model's own width and input divisor): an EpochRecord without epoch, training loss or time.
/// Throws vtrb::InputError on a bad dataset or model file.
EpochRecord EvaluateModel(const TrainerConfig& config, const std::filesystem::path& data,
                          const std::filesystem::path& model);

}  // namespace vtrb::localization::learned
