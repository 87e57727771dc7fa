#include "localization/features/extractor_factory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "localization/learned/learned_extractor.h"
#include "localization/learned/torchscript_extractor.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

void Require(bool ok, const std::string& field, const char* allowed) {
  if (!ok) throw InputError("features: field '" + field + "' must be " + allowed);
}

/// The image an extractor works on: grey, or colour-constant when configured.
cv::Mat InputImage(const robot::RgbImage& image, const FeatureExtractorConfig& config) {
  return config.colour_constant
             ? ColourConstantImage(image, config.colour_constant_alpha, config.colour_constant_gain)
             : GreyImage(image);
}

/// Copies OpenCV keypoints and descriptors into Features.
Features ToFeatures(const std::string& kind, const std::vector<cv::KeyPoint>& keypoints,
                    const cv::Mat& descriptors) {
  Features features;
  features.kind = kind;
  features.keypoints.reserve(keypoints.size());
  features.scores.reserve(keypoints.size());
  for (const cv::KeyPoint& keypoint : keypoints) {
    features.keypoints.emplace_back(keypoint.pt.x, keypoint.pt.y);
    features.scores.push_back(keypoint.response);
  }
  features.descriptors = descriptors.clone();
  return features;
}

/// SIFT (Lowe 2004) through OpenCV: sub-pixel keypoints from the scale-space fit, response as
/// score, 128-float descriptors.
class SiftExtractor : public FeatureExtractor {
 public:
  explicit SiftExtractor(const FeatureExtractorConfig& config)
      : config_(config),
        sift_(cv::SIFT::create(config.max_features, config.sift.octave_layers,
                               config.sift.contrast_threshold, config.sift.edge_threshold,
                               config.sift.sigma)),
        sift_all_(cv::SIFT::create(0, config.sift.octave_layers, config.sift.contrast_threshold,
                                   config.sift.edge_threshold, config.sift.sigma)) {}

  Features Extract(const robot::RgbImage& image, const cv::Mat& mask) const override {
    CheckKeypointMask(image, mask);
    const cv::Mat input = InputImage(image, config_);
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    if (mask.empty()) {
      sift_->detectAndCompute(input, cv::noArray(), keypoints, descriptors);
    } else {
      // OpenCV's SIFT keeps its strongest max_features before it applies a mask: detect all
      // within the mask, keep the strongest, then describe them.
      sift_all_->detect(input, keypoints, mask);
      cv::KeyPointsFilter::retainBest(keypoints, config_.max_features);
      if (keypoints.empty()) return ToFeatures("sift", {}, cv::Mat(0, 128, CV_32F));
      sift_->compute(input, keypoints, descriptors);
    }
    // OpenCV may keep a few more than asked for when responses tie at the cut.
    if (static_cast<int>(keypoints.size()) > config_.max_features) {
      keypoints.resize(config_.max_features);
      descriptors = descriptors.rowRange(0, config_.max_features);
    }
    return ToFeatures("sift", keypoints, descriptors);
  }
  std::string name() const override { return "sift"; }

 private:
  FeatureExtractorConfig config_;
  cv::Ptr<cv::SIFT> sift_;
  cv::Ptr<cv::SIFT> sift_all_;  // the same detector without a keypoint budget
};

/// ORB (Rublee et al. 2011) through OpenCV: FAST corners ranked by the Harris score, refined to
/// sub-pixel, 256-bit descriptors (32 bytes, CV_8U).
class OrbExtractor : public FeatureExtractor {
 public:
  explicit OrbExtractor(const FeatureExtractorConfig& config)
      : config_(config),
        orb_(cv::ORB::create(config.max_features, static_cast<float>(config.orb.scale_factor),
                             config.orb.levels, config.orb.edge_threshold, 0, 2,
                             cv::ORB::HARRIS_SCORE, 31, config.orb.fast_threshold)) {}

  Features Extract(const robot::RgbImage& image, const cv::Mat& mask) const override {
    CheckKeypointMask(image, mask);
    const cv::Mat input = InputImage(image, config_);
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    // ORB applies the mask on each pyramid level before it keeps that level's strongest (an
    // empty mask is none); the few keypoints that land outside it are dropped below.
    orb_->detectAndCompute(input, mask, keypoints, descriptors);

    // FAST corners sit on the pixel grid of their pyramid level: refine them on the full image.
    // The descriptor stays the one of the detected corner (the shift is below a pixel).
    if (config_.orb.refine_subpixel && !keypoints.empty()) {
      std::vector<cv::Point2f> corners;
      cv::KeyPoint::convert(keypoints, corners);
      const std::vector<cv::Point2f> detected = corners;
      cv::cornerSubPix(input, corners, cv::Size(2, 2), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.01));
      for (std::size_t i = 0; i < keypoints.size(); ++i) {
        // Keep the detection where the refinement wandered off (flat or edge-like patches).
        const cv::Point2f shift = corners[i] - detected[i];
        if (shift.dot(shift) < 1.0f) keypoints[i].pt = corners[i];
      }
    }
    // ORB masks each level in its own pixels and the refinement moves corners: keep only the
    // keypoints whose nearest full-image pixel is in the mask, with their descriptor rows.
    if (!mask.empty()) {
      std::vector<cv::KeyPoint> inside;
      cv::Mat rows(0, descriptors.cols, descriptors.type());
      for (std::size_t i = 0; i < keypoints.size(); ++i) {
        if (!InKeypointMask(mask, keypoints[i].pt.x, keypoints[i].pt.y)) continue;
        inside.push_back(keypoints[i]);
        rows.push_back(descriptors.row(static_cast<int>(i)));
      }
      keypoints = std::move(inside);
      descriptors = rows;
    }
    return ToFeatures("orb", keypoints, descriptors);
  }
  std::string name() const override { return "orb"; }

 private:
  FeatureExtractorConfig config_;
  cv::Ptr<cv::ORB> orb_;
};

}  // namespace

void CheckKeypointMask(const robot::RgbImage& image, const cv::Mat& mask) {
  if (mask.empty()) return;
  if (mask.type() != CV_8UC1 || mask.cols != image.width || mask.rows != image.height) {
    throw InputError("features: a keypoint mask must be 8-bit, one channel, of the image's " +
                     std::to_string(image.width) + "x" + std::to_string(image.height) +
                     " pixels (got " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) +
                     ", type " + std::to_string(mask.type()) + ")");
  }
}

bool InKeypointMask(const cv::Mat& mask, double u, double v) {
  if (mask.empty()) return true;
  const long col = std::lround(u);
  const long row = std::lround(v);
  return col >= 0 && row >= 0 && col < mask.cols && row < mask.rows &&
         mask.at<std::uint8_t>(static_cast<int>(row), static_cast<int>(col)) != 0;
}

void KeepBestScored(std::vector<int64_t>& candidates, const float* scores, int count) {
  if (static_cast<int>(candidates.size()) <= count) return;
  std::nth_element(candidates.begin(), candidates.begin() + count, candidates.end(),
                   [&](int64_t a, int64_t b) {
                     return scores[a] > scores[b] || (scores[a] == scores[b] && a < b);
                   });
  candidates.resize(count);
  std::sort(candidates.begin(), candidates.end());
}

cv::Mat GreyImage(const robot::RgbImage& image) {
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

cv::Mat ColourConstantImage(const robot::RgbImage& image, double alpha, double gain) {
  // log of each 8-bit level (half a level added so that black stays finite).
  std::array<double, 256> log_level{};
  for (int level = 0; level < 256; ++level) log_level[level] = std::log((level + 0.5) / 255.5);

  // I = log G - alpha log B - (1 - alpha) log R, per pixel, mapped to 8 bits around 128.
  cv::Mat out(image.height, image.width, CV_8UC1);
  for (int row = 0; row < image.height; ++row) {
    const std::uint8_t* rgb = image.Row(row);
    std::uint8_t* grey = out.ptr<std::uint8_t>(row);
    for (int col = 0; col < image.width; ++col, rgb += 3) {
      const double value =
          log_level[rgb[1]] - alpha * log_level[rgb[2]] - (1.0 - alpha) * log_level[rgb[0]];
      grey[col] = cv::saturate_cast<std::uint8_t>(128.0 + gain * value);
    }
  }
  return out;
}

std::unique_ptr<FeatureExtractor> MakeFeatureExtractor(const FeatureExtractorConfig& config) {
  // Settings every kind shares.
  Require(config.max_features >= 1, "max_features", ">= 1");
  Require(config.colour_constant_alpha >= 0.0 && config.colour_constant_alpha <= 1.0,
          "colour_constant_alpha", "in [0, 1]");
  Require(config.colour_constant_gain > 0.0, "colour_constant_gain", "> 0");

  // The kind's own settings.
  if (config.kind == "sift") {
    Require(config.sift.octave_layers >= 1, "sift.octave_layers", ">= 1");
    Require(config.sift.contrast_threshold > 0.0, "sift.contrast_threshold", "> 0");
    Require(config.sift.edge_threshold > 0.0, "sift.edge_threshold", "> 0");
    Require(config.sift.sigma > 0.0, "sift.sigma", "> 0");
    return std::make_unique<SiftExtractor>(config);
  }
  if (config.kind == "orb") {
    Require(config.orb.scale_factor > 1.0, "orb.scale_factor", "> 1");
    Require(config.orb.levels >= 1, "orb.levels", ">= 1");
    Require(config.orb.edge_threshold >= 1, "orb.edge_threshold", ">= 1");
    Require(config.orb.fast_threshold >= 1, "orb.fast_threshold", ">= 1");
    return std::make_unique<OrbExtractor>(config);
  }
  if (config.kind == "learned") {
    Require(!config.colour_constant, "colour_constant", "false for learned features");
    return MakeLearnedExtractor({.model = config.model,
                                 .max_features = config.max_features,
                                 .input_divisor = config.learned.input_divisor,
                                 .keypoint_window = config.learned.keypoint_window,
                                 .white_balance = config.learned.white_balance});
  }
  if (config.kind == "torchscript") {
    Require(!config.colour_constant, "colour_constant", "false for torchscript features");
    Require(!config.model.empty(), "model", "a TorchScript module file for torchscript features");
    return MakeTorchScriptExtractor({.model = config.model, .max_features = config.max_features});
  }
  throw InputError("features: field 'kind' must be " + std::string(kFeatureKinds) + ", not '" +
                   config.kind + "'");
}

}  // namespace vtrb::localization
