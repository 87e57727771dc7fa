#pragma once
// Features from any TorchScript feature model (no LibTorch in this header: the module sits behind a
// pimpl).

#include <filesystem>
#include <memory>

#include "localization/features/features.h"

namespace vtrb::localization {

/// Settings of the TorchScript extractor.
struct TorchScriptExtractorConfig {
  std::filesystem::path model;  ///< a TorchScript module file (required)
  int max_features = 1000;      ///< the best-scored keypoints kept, >= 1
  int threads = 0;              ///< LibTorch CPU threads, process-wide (0: one per core)
};

/// Keypoints, scores and descriptors from a TorchScript module with the interface of VT&R3's
/// LearnedFeatureExtractor, so that a module VT&R3 loads runs here too:
///   forward(image) with image [1, 3, H, W] float32, RGB in [0, 1] (the 8-bit values / 255),
///   returns a tuple of three float32 tensors:
///     keypoints   [1, 2, N]: (u, v) in the input image's pixels, pixel centres at integers;
///     descriptors [1, C, h, w], C >= 2: a dense map covering the image, of any resolution (H/8 x
///                 W/8 as SuperPoint's, or H x W), not necessarily normalised;
///     scores      [1, 1, h', w']: a dense map covering the image, of any resolution; higher is
///                 better.
/// The module runs on the CPU, in eval mode, under inference mode. Descriptors and scores are
/// sampled at each keypoint as the paper's extraction samples (learned::ReferenceSampleAt: for
/// full-size maps exactly VT&R3's own sampling); keypoints whose nearest pixel is outside the image
/// are dropped, as are those outside the mask. Of the rest, the `max_features` best-scored are
/// kept (ties to the earlier), in the module's order. Descriptors are normalised (minus the channel
/// mean, over the unbiased channel deviation) and divided by sqrt(C - 1), so the L2 distance of two
/// is sqrt(2 - 2 ZNCC). Features::kind is "torchscript"; there is no descriptor field.
/// Throws vtrb::InputError naming the model file when it is missing or not a TorchScript module
/// with a forward method, or max_features < 1; and from Extract, when forward fails on the image
/// or its outputs are not as above (naming the output and its shape), or a keypoint is not finite.
std::unique_ptr<FeatureExtractor> MakeTorchScriptExtractor(
    const TorchScriptExtractorConfig& config);

}  // namespace vtrb::localization
