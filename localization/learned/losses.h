#pragma once
// The differentiable training pipeline of the learned features: dense ZNCC softmax matching, 3D
// points from disparity, the weighted SVD pose and the losses. Includes torch/torch.h: include it
// only from the learned-feature sources and their tests.

#include <torch/torch.h>

#include "localization/learned/network.h"
#include "localization/learned/trainer.h"
#include "robot/pose.h"

namespace vtrb::localization::learned {

/// Matches found by the soft matcher for each source keypoint.
struct SoftMatches {
  torch::Tensor points;  ///< [B, N, 2] target pixel coordinates: softmax-weighted mean over pixels
  torch::Tensor zncc;    ///< [B, N] ZNCC of the source descriptor and the target's at the match
  torch::Tensor logits;  ///< [B, N, H W] the softmax's input: ZNCC / temperature
};

/// The soft matcher's logits: the ZNCC of each source descriptor ([B, C, N], normalised) with
/// every target pixel's ([B, C, H, W], normalised or not) over `temperature`: [B, N, H W].
torch::Tensor ZnccLogits(const torch::Tensor& source_descriptors, const torch::Tensor& target_dense,
                         double temperature);

/// Dense soft matching: for each source descriptor ([B, C, N], normalised), the softmax over its
/// ZNCC with every target pixel's descriptor ([B, C, H, W], DenseDescriptors: normalised or not,
/// the ZNCC normalises) at `temperature`; the match is the softmax-weighted mean of the target
/// pixel coordinates.
SoftMatches SoftMatch(const torch::Tensor& source_descriptors, const torch::Tensor& target_dense,
                      double temperature);

/// A stereo camera's intrinsics for the inverse stereo model.
struct StereoIntrinsics {
  double fu = 0.0, fv = 0.0, cu = 0.0, cv = 0.0;  ///< pixels
  double baseline_m = 0.0;
  double min_depth_m = 0.1;
  double max_depth_m = 400.0;
};

/// Dense 3D points of a disparity map ([B, 1, H, W], pixels, <= 0 invalid) in the left camera
/// frame (x right, y down, z forward; metres): p = b / d [u - cu, (fu / fv)(v - cv), fu].
/// Returns {points [B, 3, H, W], valid [B, 1, H, W] as 0 / 1} (invalid points are 0).
std::pair<torch::Tensor, torch::Tensor> PointsFromDisparity(const torch::Tensor& disparity,
                                                            const StereoIntrinsics& intrinsics);

/// Weighted rigid alignment by SVD, batched and differentiable: the T_target_source ([B, 4, 4])
/// that minimises sum_i w_i |target_i - T source_i|^2 for points [B, N, 3] and weights [B, N].
/// Weighted centroids, H = sum w (target - c_t)(source - c_s)^T, R = U diag(1, 1, det(U V^T)) V^T.
torch::Tensor WeightedSvdPose(const torch::Tensor& source, const torch::Tensor& target,
                              const torch::Tensor& weights);

/// The SE(3) logarithm of [B, 4, 4] transforms: [B, 6] = (rho, phi), translation part first.
/// Differentiable, with series expansions near the identity; computed in double precision and
/// returned in the input's type. Rotations of nearly pi lose their axis (not met in training:
/// pairs are a few degrees apart).
torch::Tensor Se3Log(const torch::Tensor& T);

/// The intrinsics of images shrunk by `divisor` (each pixel the mean of a divisor x divisor block
/// of the full image, its centre at the block's centre): f / d and (c - (d - 1) / 2) / d.
StereoIntrinsics ShrunkIntrinsics(const StereoIntrinsics& full, int divisor);

/// The relative pose of the left camera, T_target_source in camera frames ([B, 4, 4]), from the
/// vehicles' T_target_source ([B, 4, 4]) and the camera mount T_vehicle_camera ([4, 4]).
torch::Tensor CameraMotion(const torch::Tensor& T_target_source_vehicle,
                           const torch::Tensor& T_vehicle_camera);

/// Pixel coordinates in a crop ([B, N, 2]) of camera-frame points ([B, N, 3]) under a pinhole
/// `intrinsics` (of the network's input, before cropping); `crop_origin` ([B, 2]) is each crop's
/// top-left pixel. Points behind the camera land far outside any crop.
torch::Tensor ProjectToCrop(const torch::Tensor& points, const StereoIntrinsics& intrinsics,
                            const torch::Tensor& crop_origin);

/// The correspondence loss: the mean over the `mask`ed source keypoints ([B, N] 0 / 1) of minus
/// the matcher's log-probability (the log-softmax of `logits`, [B, N, H W]) at the target pixel
/// nearest to the keypoint's ground-truth position `target_pixels` ([B, N, 2], inside the H x W
/// crop where masked). 0 when nothing is masked.
torch::Tensor CorrespondenceLoss(const torch::Tensor& logits, const torch::Tensor& target_pixels,
                                 const torch::Tensor& mask, int width);

/// A training batch: image pairs cropped alike, their 3D points and ground-truth relative poses.
struct PairBatch {
  torch::Tensor source_images, target_images;  ///< [B, 3, h, w] RGB in [0, 1]
  torch::Tensor source_points, target_points;  ///< [B, 3, h, w] left-camera frame, metres
  torch::Tensor source_valid, target_valid;    ///< [B, 1, h, w], 0 / 1
  torch::Tensor T_target_source;               ///< [B, 4, 4] ground truth, vehicle frames
  torch::Tensor T_vehicle_camera;              ///< [4, 4] the left camera's mount
  StereoIntrinsics intrinsics;  ///< the left camera at the network's input size, before cropping
  torch::Tensor crop_origin;    ///< [B, 2] top-left pixel of each pair's crop at that size
};

/// The losses of a batch and what they were computed from.
struct LossTerms {
  torch::Tensor total;     ///< scalar: keypoint + pose (when on) + correspondence (when weighted)
  torch::Tensor keypoint;  ///< scalar, weighted
  torch::Tensor pose;      ///< scalar, weighted (0 when off)
  torch::Tensor correspondence;  ///< scalar, weighted (0 when its weight is 0)
  /// [B, 4, 4] T_target_source from the weighted SVD, vehicle frames, detached (the identity for
  /// pairs without enough inliers).
  torch::Tensor T_estimate;
  torch::Tensor pose_valid;  ///< [B] bool: pairs with enough inliers for a pose
  torch::Tensor inliers;     ///< [B] number of ground-truth inliers per pair
  NetworkOutput output;      ///< the network on the sources, then the targets ([2 B, ...])
};

/// The full differentiable pipeline on one batch: network on both images, keypoints, descriptors
/// and scores of the source, soft matches in the target, 3D points, ground-truth outlier removal
/// (planar error above the tolerance), weighted SVD pose in the camera frame mapped to the vehicle
/// frame, the keypoint loss (squared vehicle-frame x, y error of the ground-truth-transformed
/// source points against the matched target points) and the pose loss xi^T W xi on x, y and yaw,
/// xi = log(T_estimate T_gt^-1). With a correspondence weight, also the correspondence loss of the
/// source keypoints whose ground-truth position in the target is inside the crop and not occluded
/// (the target's depth there agrees within 5% + 0.1 m). Its gradient reaches the network through
/// the source descriptors (and their keypoints' positions) and the target's dense descriptors; the
/// ground-truth pixel itself is a constant.
LossTerms PairLoss(UNet& network, const PairBatch& batch, const LossConfig& config, bool pose_loss);

/// Matching as at inference, for validation: keypoints and their descriptors in both images of
/// `output` (the network on the batch's sources, then its targets: LossTerms::output), mutual
/// nearest neighbours by ZNCC (MatcherConfigFor("learned")). Returns [B] the number of matches per
/// pair whose 3D points (both valid) agree with the ground truth within `tolerance_m` (3D, vehicle
/// frame): the inliers a localizer with a perfect pose would count.
torch::Tensor CorrectKeypointMatches(const NetworkOutput& output, const PairBatch& batch,
                                     double tolerance_m);

/// Matching as at inference in the paper, and its check against the ground truth, for
/// validation: each source keypoint of `output` (as CorrectKeypointMatches) is matched densely,
/// to the soft-argmax of its ZNCC softmax at `temperature` over every target pixel (SoftMatch),
/// then RANSAC runs on the matches' 3D points as the localizer runs it (1000 iterations, 0.15 m),
/// and of its inliers those count whose match lies within `tolerance_px` (pixels of the network's
/// input) of where the ground truth puts the source keypoint. Returns per pair that count, and the
/// RANSAC pose's T_target_source in vehicle frames (the identity where RANSAC failed).
struct VerifiedMatches {
  std::vector<int> counts;
  std::vector<Pose3> T_estimate;
  std::vector<bool> estimated;
};
VerifiedMatches VerifyMatches(const NetworkOutput& output, const PairBatch& batch,
                              double temperature, double tolerance_px);

}  // namespace vtrb::localization::learned
