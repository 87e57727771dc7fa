#pragma once
// The learned feature extractor (no LibTorch in this header: the network sits behind a pimpl).

#include <filesystem>
#include <memory>

#include "localization/features/features.h"

namespace vtrb::localization {

/// Settings of the learned extractor.
struct LearnedExtractorConfig {
  /// Model file written by `vtrbench train`, or the paper's published weights (a `.pth` written by
  /// Python's torch.save; learned::LoadModel). Empty: the shipped model, DefaultLearnedModel().
  std::filesystem::path model;
  int max_features = 1000;  ///< the best-scored keypoints kept, >= 1
  int threads = 0;          ///< LibTorch CPU threads, process-wide (0: one per core)
  /// The network sees the image shrunk by this factor, 1 or 2 (0: the model's own divisor). A
  /// model trained at half size run with 1 sees the full image: four times the keypoints, one per
  /// 16x16 window, and a descriptor field at full resolution.
  int input_divisor = 0;
  /// Side of the windows the keypoint block takes one keypoint from, in the network's pixels: 16
  /// (the network's own), 8, 4 or 2. Each halving gives 4 times the keypoints from the same
  /// keypoint logits, of which the `max_features` best-scored are kept.
  int keypoint_window = 16;
  /// Grey-world white balance of each image before the network (learned::GreyWorldBalanced): the
  /// blue of dusk or the yellow of sodium light taken out, for a model trained on other light.
  bool white_balance = false;
};

/// The shipped model: $VTRB_LEARNED_MODEL when set, else the one in the source tree.
std::filesystem::path DefaultLearnedModel();

/// Writes `model` (a vtrbench model file or the paper's published weights, as `features: learned`
/// reads them) to `out` as a TorchScript module with VT&R3's LearnedFeatureExtractor interface
/// (learned::ExportTorchScript). Throws vtrb::InputError naming the file it cannot read or write.
void ExportLearnedModel(const std::filesystem::path& model, const std::filesystem::path& out);

/// Keypoints, scores and descriptors from the U-Net: one keypoint per 16x16 window of the
/// network's input (768 at 512x384; a model with input divisor 2 sees the image at half size: one
/// per 32x32 window of the image, 192), its score, and its 31 m-channel descriptor sampled from
/// the encoder at the keypoint only; keypoints in the full image's pixels. Scores and descriptors
/// are sampled and normalised as the paper's extraction script does (learned::ReferenceSampleAt,
/// a second sigmoid on the scores, learned::ReferenceNormalised), descriptors then divided by
/// sqrt(C - 1), so the L2 distance of two is sqrt(2 - 2 ZNCC). The features carry the image's
/// encoder maps as their descriptor field (Features::field), for the localizer's match refinement;
/// nothing is sampled from them unless asked. Throws vtrb::InputError naming the model file when it
/// cannot be loaded, and when the input divisor is not 0, 1 or 2, the keypoint window not 16, 8, 4
/// or 2, or an image's sides are not multiples of 16 x the input divisor.
std::unique_ptr<FeatureExtractor> MakeLearnedExtractor(const LearnedExtractorConfig& config);

}  // namespace vtrb::localization
