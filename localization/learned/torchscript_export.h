#pragma once
// Export of the learned-feature network as a TorchScript module for VT&R3's
// LearnedFeatureExtractor (vtr_vision). Includes torch/torch.h (network.h): include it only from
// the learned-feature sources and their tests.

#include <filesystem>

#include "localization/learned/network.h"

namespace vtrb::localization::learned {

/// Writes `network` as a TorchScript module at `path` (atomically), built in C++ without Python,
/// so that VT&R3 loads it with torch::jit::load and runs it as its learned features. Parameters
/// and buffers move with module.to(device); the module makes its other tensors on the image's.
///
/// The module, class "VtrbenchLearnedFeatures", is always in evaluation mode (batch normalisation
/// with the running statistics, whatever module.train() says):
///
///   forward(image: Tensor) -> Tuple[Tensor, Tensor, Tensor]
///     image        [1, 3, H, W] float32, RGB in [0, 1] (an 8-bit image divided by 255; VT&R3
///                  passes the cv::Mat's channel order, so a BGR image needs converting first);
///                  H and W multiples of 16 d for the input divisor d (else an AssertionError).
///   returns, all float32 and in the input image's pixels:
///     keypoints    [1, 2, N]: (u, v) of one keypoint per 16 x 16 window of the network's input
///                  (the image avg-pooled by d), windows row-major, N = H W / (16 d)^2; centre of
///                  pixel (0, 0) at (0, 0), a network keypoint u' at d u' + (d - 1) / 2.
///     descriptors  [1, 31 m, H, W] dense, not normalised: the five encoder maps (widths m .. 16m)
///                  each resized bilinearly (corners not aligned) to H x W and concatenated, as
///                  the paper's UNet returns its descriptors. VT&R3 and `features: torchscript`
///                  read it at 2u/(W - 1) - 1 (learned::ReferenceSampleAt), which for d = 1 is
///                  what `features: learned` reads from the encoder maps.
///     scores       [1, 1, H, W] in (0, 1): the score map, resized likewise when d = 2.
///
/// Attributes: int `width` (m), `input_divisor` (d) and `window` (16); every parameter and buffer
/// of the network (float32; convolution weights channels-last, as the network computes) named by
/// its module path with '_' for '.', e.g. "encoder0_layers_0_weight", "score_decoder_head_bias".
void ExportTorchScript(UNet& network, const std::filesystem::path& path);

}  // namespace vtrb::localization::learned
