#include "localization/learned/losses.h"

#include "localization/pose/point_alignment.h"
#include "robot/util/check.h"

namespace vtrb::localization::learned {

torch::Tensor ZnccLogits(const torch::Tensor& source_descriptors, const torch::Tensor& target_dense,
                         double temperature) {
  const int64_t batch = target_dense.size(0);
  const int64_t channels = target_dense.size(1);
  VTRB_CHECK(source_descriptors.size(1) == channels);
  // Without normalising the dense map: a normalised source descriptor s sums to zero, so
  // s . (t - mean(t)) = s . t and ZNCC = s . t / (C std(t)). Only the per-pixel deviation of the
  // target is needed.
  const torch::Tensor target_flat = target_dense.reshape({batch, channels, -1});
  const torch::Tensor mean = target_flat.mean(1, /*keepdim=*/true);
  const torch::Tensor mean_square = (target_flat * target_flat).mean(1, /*keepdim=*/true);
  const torch::Tensor deviation = (mean_square - mean * mean).clamp_min(0.0).add(1e-8).sqrt();
  return torch::bmm(source_descriptors.transpose(1, 2), target_flat) /
         (deviation * (static_cast<double>(channels) * temperature));
}

SoftMatches SoftMatch(const torch::Tensor& source_descriptors, const torch::Tensor& target_dense,
                      double temperature) {
  const int64_t channels = target_dense.size(1);
  const int64_t height = target_dense.size(2);
  const int64_t width = target_dense.size(3);

  const torch::Tensor logits = ZnccLogits(source_descriptors, target_dense, temperature);
  const torch::Tensor weights = torch::softmax(logits, -1);

  // The match: softmax-weighted mean of the target's pixel coordinates.
  const auto options = target_dense.options();
  const torch::Tensor u = torch::arange(width, options).repeat({height});
  const torch::Tensor v = torch::arange(height, options).repeat_interleave(width);
  const torch::Tensor coordinates = torch::stack({u, v}, -1);  // [H W, 2]
  SoftMatches matches;
  matches.points = torch::matmul(weights, coordinates);

  // The ZNCC with the target descriptor at the matched point.
  const torch::Tensor matched = NormaliseDescriptors(
      SampleAt(target_dense, matches.points, static_cast<int>(width), static_cast<int>(height)));
  matches.zncc = (matched * source_descriptors).sum(1) / static_cast<double>(channels);
  matches.logits = logits;
  return matches;
}

std::pair<torch::Tensor, torch::Tensor> PointsFromDisparity(const torch::Tensor& disparity,
                                                            const StereoIntrinsics& intrinsics) {
  const int64_t height = disparity.size(2);
  const int64_t width = disparity.size(3);
  const auto options = disparity.options();
  const torch::Tensor u = torch::arange(width, options).view({1, 1, 1, width});
  const torch::Tensor v = torch::arange(height, options).view({1, 1, height, 1});

  // Inverse stereo model where the disparity is positive; depth range check.
  const torch::Tensor positive = disparity > 0;
  const torch::Tensor safe = torch::where(positive, disparity, torch::ones_like(disparity));
  const torch::Tensor scale = intrinsics.baseline_m / safe;
  const torch::Tensor z = scale * intrinsics.fu;
  const torch::Tensor x = scale * (u - intrinsics.cu);
  const torch::Tensor y = scale * (intrinsics.fu / intrinsics.fv) * (v - intrinsics.cv);
  const torch::Tensor valid =
      (positive & (z >= intrinsics.min_depth_m) & (z <= intrinsics.max_depth_m))
          .to(options.dtype());
  return {torch::cat({x, y, z}, 1) * valid, valid};
}

torch::Tensor WeightedSvdPose(const torch::Tensor& source, const torch::Tensor& target,
                              const torch::Tensor& weights) {
  // Weighted centroids and the centred points.
  const torch::Tensor w = weights.unsqueeze(-1);  // [B, N, 1]
  const torch::Tensor w_sum = w.sum(1, /*keepdim=*/true).clamp_min(1e-12);
  const torch::Tensor c_source = (w * source).sum(1, true) / w_sum;  // [B, 1, 3]
  const torch::Tensor c_target = (w * target).sum(1, true) / w_sum;
  const torch::Tensor q_source = source - c_source;
  const torch::Tensor q_target = target - c_target;

  // H = sum w q_t q_s^T and its SVD; the determinant fix keeps R a proper rotation.
  const torch::Tensor H = torch::bmm((w * q_target).transpose(1, 2), q_source);  // [B, 3, 3]
  const auto [U, S, Vh] = torch::linalg::svd(H, /*full_matrices=*/false, c10::nullopt);
  const torch::Tensor det = torch::linalg::det(torch::bmm(U, Vh)).detach();
  torch::Tensor D = torch::ones({H.size(0), 3}, H.options());
  D = torch::cat({D.narrow(1, 0, 2), det.unsqueeze(1)}, 1);
  const torch::Tensor R = torch::bmm(U * D.unsqueeze(1), Vh);
  const torch::Tensor t = c_target.transpose(1, 2) - torch::bmm(R, c_source.transpose(1, 2));

  // Assemble [R t; 0 1].
  const torch::Tensor top = torch::cat({R, t}, 2);  // [B, 3, 4]
  torch::Tensor bottom = torch::zeros({H.size(0), 1, 4}, H.options());
  bottom.select(2, 3).fill_(1.0);
  return torch::cat({top, bottom}, 1);
}

torch::Tensor ProjectToCrop(const torch::Tensor& points, const StereoIntrinsics& intrinsics,
                            const torch::Tensor& crop_origin) {
  const torch::Tensor x = points.select(2, 0), y = points.select(2, 1), z = points.select(2, 2);
  const torch::Tensor in_front = z > 1e-6;
  const torch::Tensor safe_z = torch::where(in_front, z, torch::ones_like(z));
  const torch::Tensor u = intrinsics.fu * x / safe_z + intrinsics.cu;
  const torch::Tensor v = intrinsics.fv * y / safe_z + intrinsics.cv;
  const torch::Tensor pixels = torch::stack({u, v}, -1) - crop_origin.unsqueeze(1);
  return torch::where(in_front.unsqueeze(-1), pixels, torch::full_like(pixels, -1e6));
}

torch::Tensor CorrespondenceLoss(const torch::Tensor& logits, const torch::Tensor& target_pixels,
                                 const torch::Tensor& mask, int width) {
  const int64_t pixels = logits.size(2);
  const torch::Tensor nearest = target_pixels.detach().round().to(torch::kLong);
  const torch::Tensor index =
      (nearest.select(2, 1) * width + nearest.select(2, 0)).clamp(0, pixels - 1);
  // The log-softmax at the index, without a second [B, N, H W] tensor.
  const torch::Tensor log_p =
      logits.gather(2, index.unsqueeze(2)).squeeze(2) - torch::logsumexp(logits, 2);  // [B, N]
  const torch::Tensor masked = torch::where(mask > 0, log_p, torch::zeros_like(log_p));
  return -masked.sum() / mask.sum().clamp_min(1.0);
}

StereoIntrinsics ShrunkIntrinsics(const StereoIntrinsics& full, int divisor) {
  const double d = divisor;
  StereoIntrinsics shrunk = full;
  shrunk.fu = full.fu / d;
  shrunk.fv = full.fv / d;
  shrunk.cu = (full.cu - 0.5 * (d - 1.0)) / d;
  shrunk.cv = (full.cv - 0.5 * (d - 1.0)) / d;
  return shrunk;
}

namespace {

/// [B, 3] -> [B, 3, 3] skew-symmetric matrices.
torch::Tensor Hat(const torch::Tensor& w) {
  const torch::Tensor zero = torch::zeros_like(w.select(1, 0));
  const torch::Tensor wx = w.select(1, 0), wy = w.select(1, 1), wz = w.select(1, 2);
  return torch::stack({torch::stack({zero, -wz, wy}, 1), torch::stack({wz, zero, -wx}, 1),
                       torch::stack({-wy, wx, zero}, 1)},
                      1);
}

}  // namespace

torch::Tensor Se3Log(const torch::Tensor& T_in) {
  // In double precision: the coefficients below cancel badly in float32 for small angles.
  const torch::Tensor T = T_in.to(torch::kFloat64);
  const torch::Tensor R = T.narrow(1, 0, 3).narrow(2, 0, 3);
  const torch::Tensor t = T.narrow(1, 0, 3).select(2, 3);  // [B, 3]

  // Rotation angle from the trace and the skew part (sin(theta) times the axis).
  auto at = [&](int r, int c) { return R.select(1, r).select(1, c); };
  const torch::Tensor vee =
      0.5 * torch::stack({at(2, 1) - at(1, 2), at(0, 2) - at(2, 0), at(1, 0) - at(0, 1)}, 1);
  const torch::Tensor cos = 0.5 * (R.diagonal(0, 1, 2).sum(1) - 1.0);
  const torch::Tensor sin = (vee.pow(2).sum(1) + 1e-30).sqrt();
  const torch::Tensor theta = torch::atan2(sin, cos);

  // phi = theta / sin(theta) vee, with its series near zero.
  const torch::Tensor tiny = theta < 1e-3;
  const torch::Tensor safe_sin = torch::where(tiny, torch::ones_like(sin), sin);
  const torch::Tensor theta2 = theta.pow(2);
  const torch::Tensor factor =
      torch::where(tiny, 1.0 + theta2 / 6.0 + 7.0 * theta2.pow(2) / 360.0, theta / safe_sin);
  const torch::Tensor phi = vee * factor.unsqueeze(1);

  // rho = J^-1 t, J^-1 = I - phi^/2 + c phi^2 with c = (1 - theta sin / (2 (1 - cos))) / theta^2,
  // from its series 1/12 + theta^2/720 + theta^4/30240 below 0.1 rad.
  const torch::Tensor small = theta < 0.1;
  const torch::Tensor safe_theta = torch::where(small, torch::ones_like(theta), theta);
  const torch::Tensor safe_one_minus_cos = torch::where(small, torch::ones_like(cos), 1.0 - cos);
  const torch::Tensor safe_theta_sin = torch::where(small, torch::ones_like(sin), sin);
  const torch::Tensor c = torch::where(
      small, 1.0 / 12.0 + theta2 / 720.0 + theta2.pow(2) / 30240.0,
      (1.0 - safe_theta * safe_theta_sin / (2.0 * safe_one_minus_cos)) / safe_theta.pow(2));
  const torch::Tensor Phi = Hat(phi);
  const torch::Tensor eye = torch::eye(3, T.options()).expand_as(Phi);
  const torch::Tensor J_inv = eye - 0.5 * Phi + c.view({-1, 1, 1}) * torch::bmm(Phi, Phi);
  const torch::Tensor rho = torch::bmm(J_inv, t.unsqueeze(2)).squeeze(2);
  return torch::cat({rho, phi}, 1).to(T_in.scalar_type());
}

namespace {

/// Applies [4, 4] or [B, 4, 4] transforms to points [B, N, 3].
torch::Tensor Transform(const torch::Tensor& T, const torch::Tensor& points) {
  const torch::Tensor R = T.narrow(-2, 0, 3).narrow(-1, 0, 3);
  const torch::Tensor t = T.narrow(-2, 0, 3).select(-1, 3);
  return torch::matmul(points, R.transpose(-1, -2)) + t.unsqueeze(-2);
}

/// Inverse of rigid transforms [..., 4, 4].
torch::Tensor InverseRigid(const torch::Tensor& T) {
  const torch::Tensor R_t = T.narrow(-2, 0, 3).narrow(-1, 0, 3).transpose(-1, -2);
  const torch::Tensor t = T.narrow(-2, 0, 3).narrow(-1, 3, 1);
  torch::Tensor inverse = T.clone();
  inverse.narrow(-2, 0, 3).narrow(-1, 0, 3).copy_(R_t);
  inverse.narrow(-2, 0, 3).narrow(-1, 3, 1).copy_(-torch::matmul(R_t, t));
  return inverse;
}

}  // namespace

namespace {

/// The source and target halves of the network's output on cat(sources, targets).
std::pair<NetworkOutput, NetworkOutput> SplitPairs(const NetworkOutput& both, int64_t batch) {
  auto half = [&](const torch::Tensor& x, int64_t first) { return x.narrow(0, first, batch); };
  NetworkOutput source, target;
  source.keypoint_logits = half(both.keypoint_logits, 0);
  target.keypoint_logits = half(both.keypoint_logits, batch);
  source.scores = half(both.scores, 0);
  target.scores = half(both.scores, batch);
  for (const torch::Tensor& map : both.encoder) {
    source.encoder.push_back(half(map, 0));
    target.encoder.push_back(half(map, batch));
  }
  return {source, target};
}

}  // namespace

torch::Tensor CameraMotion(const torch::Tensor& T_target_source_vehicle,
                           const torch::Tensor& T_vehicle_camera) {
  return torch::matmul(InverseRigid(T_vehicle_camera),
                       torch::matmul(T_target_source_vehicle, T_vehicle_camera.unsqueeze(0)));
}

LossTerms PairLoss(UNet& network, const PairBatch& batch, const LossConfig& config,
                   bool pose_loss) {
  const int64_t batch_size = batch.source_images.size(0);
  const int height = static_cast<int>(batch.source_images.size(2));
  const int width = static_cast<int>(batch.source_images.size(3));

  // The network on both images of every pair at once.
  LossTerms terms;
  terms.output = network->forward(torch::cat({batch.source_images, batch.target_images}, 0));
  const auto [source, target] = SplitPairs(terms.output, batch_size);

  // Source keypoints with their descriptors and scores; soft matches in the target.
  const torch::Tensor keypoints = WindowKeypoints(source.keypoint_logits);
  const torch::Tensor descriptors = DescriptorsAt(source.encoder, keypoints, width, height);
  const torch::Tensor source_scores = SampleAt(source.scores, keypoints, width, height).squeeze(1);
  const torch::Tensor target_dense = DenseDescriptors(target.encoder, width, height);
  const SoftMatches matches = SoftMatch(descriptors, target_dense, config.temperature);
  const torch::Tensor target_scores =
      SampleAt(target.scores, matches.points, width, height).squeeze(1);
  const torch::Tensor weights = 0.5 * (matches.zncc + 1.0) * source_scores * target_scores;

  // 3D points at the keypoints and matches (camera frame), valid where all four neighbours are.
  const torch::Tensor source_camera =
      SampleAt(batch.source_points, keypoints, width, height).transpose(1, 2);
  const torch::Tensor target_camera =
      SampleAt(batch.target_points, matches.points, width, height).transpose(1, 2);
  const torch::Tensor source_valid =
      SampleAt(batch.source_valid, keypoints, width, height).squeeze(1) > 0.999;
  const torch::Tensor valid =
      source_valid &
      (SampleAt(batch.target_valid, matches.points, width, height).squeeze(1) > 0.999);
  const torch::Tensor source_vehicle = Transform(batch.T_vehicle_camera, source_camera);
  const torch::Tensor target_vehicle = Transform(batch.T_vehicle_camera, target_camera);

  // Ground-truth outlier removal on the planar error.
  const torch::Tensor predicted = Transform(batch.T_target_source, source_vehicle);
  const torch::Tensor error_xy = (predicted - target_vehicle).narrow(2, 0, 2);
  const torch::Tensor error2 = error_xy.pow(2).sum(2);
  const torch::Tensor inlier =
      (valid & (error2.detach() < config.outlier_tolerance_m * config.outlier_tolerance_m))
          .to(weights.dtype());
  const torch::Tensor inlier_count = inlier.sum(1);

  // Keypoint loss: mean squared planar error over the inliers of each pair.
  terms.inliers = inlier_count.detach();
  terms.keypoint =
      config.keypoint_weight * ((inlier * error2).sum(1) / inlier_count.clamp_min(1.0)).mean();

  // Pose from the weighted SVD in the camera frame, mapped to the vehicle frame, for the pairs
  // with enough inliers only (the SVD's gradient is undefined for degenerate point sets).
  terms.pose_valid = inlier_count.detach() >= config.min_pose_inliers;
  terms.T_estimate = torch::eye(4, weights.options()).repeat({batch_size, 1, 1});
  terms.pose = torch::zeros({}, weights.options());
  const torch::Tensor index = terms.pose_valid.nonzero().squeeze(1);
  if (index.numel() > 0) {
    auto pick = [&](const torch::Tensor& x) { return x.index_select(0, index); };
    const torch::Tensor T_target_source_camera =
        WeightedSvdPose(pick(source_camera), pick(target_camera), pick(weights) * pick(inlier));
    const torch::Tensor T_estimate =
        torch::matmul(batch.T_vehicle_camera,
                      torch::matmul(T_target_source_camera, InverseRigid(batch.T_vehicle_camera)));
    terms.T_estimate.index_copy_(0, index, T_estimate.detach());

    // Pose loss on x, y and yaw of log(T_estimate T_gt^-1).
    const torch::Tensor xi =
        Se3Log(torch::matmul(T_estimate, InverseRigid(pick(batch.T_target_source))));
    const torch::Tensor per_pair = config.pose_weight_x * xi.select(1, 0).pow(2) +
                                   config.pose_weight_y * xi.select(1, 1).pow(2) +
                                   config.pose_weight_yaw * xi.select(1, 5).pow(2);
    if (pose_loss) terms.pose = per_pair.mean();
  }
  // Correspondence loss: where the ground truth puts each source keypoint, and each of
  // `correspondence_points` more source pixels drawn at random among those with a point, in the
  // target crop; kept where it is inside the crop and visible there.
  terms.correspondence = torch::zeros({}, weights.options());
  if (config.correspondence_weight > 0.0) {
    torch::Tensor logits = matches.logits;
    torch::Tensor points = source_camera;
    torch::Tensor has_point = source_valid;
    if (config.correspondence_points > 0) {
      const torch::Tensor drawn = torch::multinomial(
          batch.source_valid.reshape({batch_size, -1}) + 1e-6, config.correspondence_points,
          /*replacement=*/false);  // [B, K] pixel indices
      const torch::Tensor pixels =
          torch::stack({drawn.remainder(width), drawn.div(width, "floor")}, -1).to(weights.dtype());
      logits = torch::cat({logits, ZnccLogits(DescriptorsAt(source.encoder, pixels, width, height),
                                              target_dense, config.temperature)},
                          1);
      points = torch::cat(
          {points, SampleAt(batch.source_points, pixels, width, height).transpose(1, 2)}, 1);
      has_point = torch::cat(
          {has_point, SampleAt(batch.source_valid, pixels, width, height).squeeze(1) > 0.999}, 1);
    }
    const torch::Tensor in_target =
        Transform(CameraMotion(batch.T_target_source, batch.T_vehicle_camera), points).detach();
    const torch::Tensor pixels = ProjectToCrop(in_target, batch.intrinsics, batch.crop_origin);
    const torch::Tensor u = pixels.select(2, 0), v = pixels.select(2, 1);
    const torch::Tensor inside = (u >= 0) & (u <= width - 1) & (v >= 0) & (v <= height - 1);
    const torch::Tensor clamped = torch::stack({u.clamp(0, width - 1), v.clamp(0, height - 1)}, -1);
    const torch::Tensor seen_depth =
        SampleAt(batch.target_points, clamped, width, height).select(1, 2);
    const torch::Tensor seen_valid =
        SampleAt(batch.target_valid, clamped, width, height).squeeze(1) > 0.999;
    const torch::Tensor depth = in_target.select(2, 2);
    const torch::Tensor visible = seen_valid & ((seen_depth - depth).abs() < 0.05 * depth + 0.1);
    const torch::Tensor mask = (has_point & inside & visible).to(weights.dtype());
    terms.correspondence =
        config.correspondence_weight * CorrespondenceLoss(logits, clamped, mask, width);
  }
  terms.total = terms.keypoint + terms.pose + terms.correspondence;
  return terms;
}

torch::Tensor CorrectKeypointMatches(const NetworkOutput& output, const PairBatch& batch,
                                     double tolerance_m) {
  const int height = static_cast<int>(batch.source_images.size(2));
  const int width = static_cast<int>(batch.source_images.size(3));
  const auto [source, target] = SplitPairs(output, batch.source_images.size(0));
  const torch::Tensor source_keypoints = WindowKeypoints(source.keypoint_logits);
  const torch::Tensor target_keypoints = WindowKeypoints(target.keypoint_logits);
  const torch::Tensor source_descriptors =
      DescriptorsAt(source.encoder, source_keypoints, width, height);  // [B, C, N]
  const torch::Tensor target_descriptors =
      DescriptorsAt(target.encoder, target_keypoints, width, height);

  // Mutual nearest neighbours by ZNCC.
  const torch::Tensor zncc = torch::bmm(source_descriptors.transpose(1, 2), target_descriptors);
  const torch::Tensor best_target = zncc.argmax(2);  // [B, N]
  const torch::Tensor best_source = zncc.argmax(1);  // [B, N]
  const torch::Tensor own =
      torch::arange(best_target.size(1), best_target.options()).unsqueeze(0).expand_as(best_target);
  const torch::Tensor mutual = best_source.gather(1, best_target) == own;

  // 3D points at both ends of each match, in the vehicle frames; the ground truth's error.
  auto points_at = [&](const torch::Tensor& points, const torch::Tensor& valid,
                       const torch::Tensor& keypoints) {
    return std::pair{
        Transform(batch.T_vehicle_camera,
                  SampleAt(points, keypoints, width, height).transpose(1, 2)),  // [B, N, 3]
        SampleAt(valid, keypoints, width, height).squeeze(1) > 0.999};          // [B, N]
  };
  const auto [source_points, source_valid] =
      points_at(batch.source_points, batch.source_valid, source_keypoints);
  const auto [target_points, target_valid] =
      points_at(batch.target_points, batch.target_valid, target_keypoints);
  const torch::Tensor matched_points =
      target_points.gather(1, best_target.unsqueeze(2).expand({-1, -1, 3}));
  const torch::Tensor matched_valid = target_valid.gather(1, best_target);
  const torch::Tensor error =
      (Transform(batch.T_target_source, source_points) - matched_points).norm(2, 2);
  return (mutual & source_valid & matched_valid & (error < tolerance_m)).sum(1);
}

VerifiedMatches VerifyMatches(const NetworkOutput& output, const PairBatch& batch,
                              double temperature, double tolerance_px) {
  const int height = static_cast<int>(batch.source_images.size(2));
  const int width = static_cast<int>(batch.source_images.size(3));
  const int64_t batch_size = batch.source_images.size(0);
  const auto [source, target] = SplitPairs(output, batch_size);

  // The paper's inference: each source keypoint's match is the soft-argmax of its ZNCC softmax
  // over every target pixel.
  const torch::Tensor keypoints = WindowKeypoints(source.keypoint_logits);
  const torch::Tensor matched =
      SoftMatch(DescriptorsAt(source.encoder, keypoints, width, height),
                DenseDescriptors(target.encoder, width, height), temperature)
          .points;

  // Camera-frame points and validity at both ends of each match; where the ground truth puts
  // each source keypoint in the target crop.
  const torch::Tensor source_camera =
      SampleAt(batch.source_points, keypoints, width, height).transpose(1, 2);  // [B, N, 3]
  const torch::Tensor target_camera =
      SampleAt(batch.target_points, matched, width, height).transpose(1, 2);
  const torch::Tensor valid_tensor =
      ((SampleAt(batch.source_valid, keypoints, width, height).squeeze(1) > 0.999) &
       (SampleAt(batch.target_valid, matched, width, height).squeeze(1) > 0.999))
          .cpu();
  const torch::Tensor truth_tensor =
      ProjectToCrop(
          Transform(CameraMotion(batch.T_target_source, batch.T_vehicle_camera), source_camera),
          batch.intrinsics, batch.crop_origin)
          .cpu();
  const torch::Tensor source_tensor = Transform(batch.T_vehicle_camera, source_camera).cpu();
  const torch::Tensor target_tensor = Transform(batch.T_vehicle_camera, target_camera).cpu();
  const torch::Tensor matched_cpu = matched.cpu();
  const auto truth = truth_tensor.accessor<float, 3>();
  const auto source_vehicle = source_tensor.accessor<float, 3>();
  const auto target_vehicle = target_tensor.accessor<float, 3>();
  const auto target_pixels = matched_cpu.accessor<float, 3>();
  const auto valid = valid_tensor.accessor<bool, 2>();

  const RansacPoseEstimator ransac({.iterations = 1000,
                                    .inlier_tolerance_m = 0.15,
                                    .stop_inlier_ratio = 0.9,
                                    .min_inliers = 6,
                                    .seed = 11});
  VerifiedMatches verified;
  for (int64_t b = 0; b < batch_size; ++b) {
    std::vector<Eigen::Vector3d> from, to;
    std::vector<int64_t> index;
    for (int64_t i = 0; i < matched.size(1); ++i) {
      if (!valid[b][i]) continue;
      from.emplace_back(source_vehicle[b][i][0], source_vehicle[b][i][1], source_vehicle[b][i][2]);
      to.emplace_back(target_vehicle[b][i][0], target_vehicle[b][i][1], target_vehicle[b][i][2]);
      index.push_back(i);
    }
    const PoseEstimate estimate = ransac.Estimate(from, to);
    int count = 0;
    for (const int k : estimate.inliers) {
      const int64_t i = index[k];
      const double du = target_pixels[b][i][0] - truth[b][i][0];
      const double dv = target_pixels[b][i][1] - truth[b][i][1];
      if (std::hypot(du, dv) <= tolerance_px) ++count;
    }
    verified.counts.push_back(estimate.success ? count : 0);
    verified.T_estimate.push_back(estimate.success ? estimate.T_target_source : Pose3::Identity());
    verified.estimated.push_back(estimate.success);
  }
  return verified;
}

}  // namespace vtrb::localization::learned
