#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "localization/features/features.h"
#include "localization/features/learned_options.h"

namespace vtrb::localization {

/// Settings of a feature extractor; `kind` picks the implementation.
struct FeatureExtractorConfig {
  std::string kind = "sift";  ///< "sift", "orb", "learned" or "torchscript"
  int max_features = 1000;    ///< the strongest keypoints kept, >= 1
  /// Extract from the one-channel colour-constant (illumination-invariant) image of
  /// ColourConstantImage instead of the grey image.
  bool colour_constant = false;
  /// alpha of the log-chromaticity transform, in [0, 1]. 0.48 is the value Maddern et al. (2014)
  /// give for the Bumblebee2 (its sensor and filters are those of the XB3): it depends only on the
  /// peak wavelengths of the camera's R, G, B responses.
  double colour_constant_alpha = 0.48;
  /// Grey levels per unit of the log-chromaticity value (the 8-bit image is 128 + gain * value).
  double colour_constant_gain = 128.0;

  /// The model file: for "learned", a vtrbench model or the paper's published weights (empty: the
  /// shipped model); for "torchscript", the TorchScript module (required).
  std::filesystem::path model;
  /// The learned network's options (LearnedOptions).
  LearnedOptions learned;

  /// SIFT settings (OpenCV's names and defaults).
  struct Sift {
    int octave_layers = 3;
    double contrast_threshold = 0.04;
    double edge_threshold = 10.0;
    double sigma = 1.6;
  } sift;

  /// ORB settings (OpenCV's names and defaults, except the scale factor).
  struct Orb {
    double scale_factor = 1.2;  ///< pyramid ratio, > 1
    int levels = 8;
    int edge_threshold = 31;  ///< pixels of border without keypoints
    int fast_threshold = 20;
    bool refine_subpixel = true;  ///< refine corners to sub-pixel with cv::cornerSubPix
  } orb;
};

/// The extractor kinds, as configs' error messages list them.
inline constexpr const char* kFeatureKinds = "sift, orb, learned or torchscript";

/// Whether `kind` names an extractor: "sift", "orb", "learned" or "torchscript" (the one list
/// configs check).
inline bool IsFeatureKind(const std::string& kind) {
  return kind == "sift" || kind == "orb" || kind == "learned" || kind == "torchscript";
}

/// Whether `budget` is a keypoint budget (max_features) that configs accept: 1 to 10000.
inline bool IsFeatureBudget(int budget) { return budget >= 1 && budget <= 10000; }

/// Makes the extractor that `config.kind` names. Throws vtrb::InputError naming the field when a
/// value is out of range or the kind is unknown, and when the learned model cannot be loaded.
std::unique_ptr<FeatureExtractor> MakeFeatureExtractor(const FeatureExtractorConfig& config);

/// The one-parameter log-chromaticity image of Maddern et al. (2014), "Illumination invariant
/// imaging": I = log G - alpha log B - (1 - alpha) log R (the usual 0.5 offset is dropped),
/// mapped to 8 bits as 128 + gain * I. Scaling all channels by the same factor (brighter or dimmer
/// light) leaves it unchanged; so does a change of the light's colour temperature for a camera
/// with narrow-band responses. Returns CV_8UC1 of the image's size.
cv::Mat ColourConstantImage(const robot::RgbImage& image, double alpha, double gain = 128.0);

/// The grey (luma) image of an RGB image, CV_8UC1.
cv::Mat GreyImage(const robot::RgbImage& image);

}  // namespace vtrb::localization
