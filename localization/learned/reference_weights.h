#pragma once
// The published weights of the paper's U-Net (utiasASRL/deep_learned_visual_features). Includes
// torch/torch.h: include it only from the learned-feature sources and their tests.

#include <filesystem>
#include <map>
#include <string>

#include "localization/learned/network.h"

namespace vtrb::localization::learned {

/// The network held by a state dict of the paper's `UNet(3, 1, m)`, saved by Python's torch.save
/// either bare or as the `model_state_dict` of a training checkpoint (learned::ReadTorchStateDict),
/// at any first-layer width m. Returns UNet(m) with input divisor 1, in evaluation mode, whose
/// outputs equal the reference network's:
/// - names: `inc`, `down1`..`down4` are encoder0..4, `up1_pts`..`up4_pts` and `outc_pts` the
///   keypoint decoder's steps and head, `*_score` the score decoder's (a `module.` prefix, as
///   DataParallel writes it, is dropped);
/// - the reference's convolutions before a batch norm carry a bias; ours do not, so each bias is
///   folded into the batch norm's running mean (mean - bias), which is exact in evaluation mode;
/// - the reference's decoders concatenate (skip, upsampled) and ours (upsampled, skip), so the
///   first convolution of each decoder step has its input channels reordered.
/// Throws vtrb::InputError naming the file and what differs: a missing or unexpected tensor, a
/// tensor of another shape, or no `inc.double_conv.0.weight` to take the width from.
UNet LoadReferenceWeights(const std::filesystem::path& path);

/// The inverse: `network`'s tensors (input divisor 1) under the reference's names, with the
/// reference's layout (decoder input channels in its order, zero convolution biases). Writing
/// these with torch.save gives a file LoadReferenceWeights reads back to the same network.
std::map<std::string, torch::Tensor> ReferenceStateDict(UNet& network);

}  // namespace vtrb::localization::learned
