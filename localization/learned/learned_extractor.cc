#include "localization/learned/learned_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <thread>

#include "localization/features/extractor_factory.h"
#include "localization/learned/model_file.h"
#include "localization/learned/network.h"
#include "localization/learned/torchscript_export.h"
#include "robot/util/input_error.h"

#ifndef VTRB_LEARNED_MODEL_PATH
#error "VTRB_LEARNED_MODEL_PATH must name the shipped model"
#endif

namespace vtrb::localization {

std::filesystem::path DefaultLearnedModel() {
  if (const char* path = std::getenv("VTRB_LEARNED_MODEL"); path && *path) return path;
  return VTRB_LEARNED_MODEL_PATH;
}

namespace {

/// Descriptors of one image at any pixel, from its encoder maps: sampled exactly as at the
/// keypoints.
class EncoderField : public DescriptorField {
 public:
  EncoderField(std::vector<torch::Tensor> encoder, int width, int height, int divisor)
      : encoder_(std::move(encoder)), width_(width), height_(height), divisor_(divisor) {}

  cv::Mat At(const std::vector<Eigen::Vector2f>& pixels, int groups) const override {
    torch::InferenceMode inference;
    const int count = static_cast<int>(pixels.size());
    // Full-image pixels to the network's: full pixel d u + (d - 1) / 2 is the centre of shrunk
    // pixel u.
    torch::Tensor points = torch::empty({1, count, 2}, torch::kFloat32);
    float* p = points.data_ptr<float>();
    for (int i = 0; i < count; ++i) {
      p[2 * i] = (pixels[i].x() - 0.5f * (divisor_ - 1)) / divisor_;
      p[2 * i + 1] = (pixels[i].y() - 0.5f * (divisor_ - 1)) / divisor_;
    }
    cv::Mat rows;
    if (count == 0) return rows;
    const int levels = groups > 0 ? std::min<int>(groups, encoder_.size()) : encoder_.size();
    const std::vector<torch::Tensor> maps(encoder_.begin(), encoder_.begin() + levels);
    const torch::Tensor descriptors = ScaledDescriptors(maps, points, width_, height_);
    rows.create(count, static_cast<int>(descriptors.size(1)), CV_32F);
    std::copy_n(descriptors.data_ptr<float>(), descriptors.numel(), rows.ptr<float>());
    return rows;
  }

  cv::Size image_size() const override { return {width_ * divisor_, height_ * divisor_}; }

  std::vector<int> channel_groups() const override {
    std::vector<int> groups;
    for (const torch::Tensor& map : encoder_) groups.push_back(static_cast<int>(map.size(1)));
    return groups;
  }

  /// Descriptors [N, C] at network pixels [1, N, 2], sampled and normalised as the paper's
  /// extraction does (learned::ReferenceSampleAt, learned::ReferenceNormalised), then divided by
  /// sqrt(C - 1) to unit length.
  static torch::Tensor ScaledDescriptors(const std::vector<torch::Tensor>& encoder,
                                         const torch::Tensor& points, int width, int height) {
    std::vector<torch::Tensor> parts;
    for (const torch::Tensor& map : encoder) {
      parts.push_back(learned::ReferenceSampleAt(map, points, width, height));
    }
    const torch::Tensor descriptors = learned::ReferenceNormalised(torch::cat(parts, 1))[0].t();
    return (descriptors / std::sqrt(static_cast<double>(descriptors.size(1) - 1))).contiguous();
  }

 private:
  std::vector<torch::Tensor> encoder_;
  int width_, height_, divisor_;
};

class LearnedExtractor : public FeatureExtractor {
 public:
  explicit LearnedExtractor(const LearnedExtractorConfig& config)
      : config_(config),
        model_(config.model.empty() ? DefaultLearnedModel() : config.model),
        network_(learned::LoadModel(model_)) {
    if (config.max_features < 1) throw InputError("features: field 'max_features' must be >= 1");
    if (!IsLearnedInputDivisor(config.input_divisor)) {
      throw InputError("features: field 'learned_input_divisor' must be 0 (the model's), 1 or 2");
    }
    if (!IsLearnedKeypointWindow(config.keypoint_window)) {
      throw InputError("features: field 'learned_keypoint_window' must be 16, 8, 4 or 2");
    }
    divisor_ = config.input_divisor > 0 ? config.input_divisor : network_->input_divisor();
    // LibTorch's CPU threads (process-wide): as configured, else one per core.
    const int threads = config.threads > 0
                            ? config.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    torch::set_num_threads(threads);
  }

  Features Extract(const robot::RgbImage& image, const cv::Mat& mask) const override {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
      throw InputError("learned features: an empty image, or pixels that do not fill " +
                       std::to_string(image.width) + "x" + std::to_string(image.height) + "x3");
    }
    const int divisor = divisor_;
    if ((image.width / divisor) % learned::kWindow != 0 ||
        (image.height / divisor) % learned::kWindow != 0 || image.width % divisor != 0 ||
        image.height % divisor != 0) {
      throw InputError("learned features: image of " + std::to_string(image.width) + "x" +
                       std::to_string(image.height) + " pixels; this model needs sides that are " +
                       "multiples of " + std::to_string(learned::kWindow * divisor));
    }
    CheckKeypointMask(image, mask);
    torch::InferenceMode inference;

    // The image at the network's scale (area average when shrunk).
    const int width = image.width / divisor;
    const int height = image.height / divisor;
    torch::Tensor input = learned::ImageTensor(image.pixels.data(), image.width, image.height);
    if (divisor > 1) {
      input = torch::nn::functional::avg_pool2d(
          input, torch::nn::functional::AvgPool2dFuncOptions(divisor));
    }
    if (config_.white_balance) input = learned::GreyWorldBalanced(input);

    // Network, keypoints [1, N, 2] and their scores.
    const learned::NetworkOutput out = network_->forward(input);
    const torch::Tensor keypoints =
        learned::WindowKeypoints(out.keypoint_logits, config_.keypoint_window);
    if (!torch::isfinite(keypoints).all().item<bool>()) {
      throw InputError("learned features: model '" + model_.string() +
                       "' gives keypoints that are not finite (NaN or infinite weights?)");
    }
    // Scores as the paper's extraction reports them: its script applies the sigmoid a second time
    // to the network's (already sigmoid) score map before sampling it.
    const torch::Tensor scores =
        learned::ReferenceSampleAt(torch::sigmoid(out.scores), keypoints, width, height).view({-1});

    // The best-scored keypoints within the mask, in window order. Keypoint u in the network's
    // pixels is d u + (d - 1) / 2 in the full image's.
    const int count = static_cast<int>(keypoints.size(1));
    std::vector<int64_t> order;
    order.reserve(count);
    const float* network_uv = keypoints.data_ptr<float>();
    for (int i = 0; i < count; ++i) {
      if (InKeypointMask(mask, network_uv[2 * i] * divisor + 0.5 * (divisor - 1),
                         network_uv[2 * i + 1] * divisor + 0.5 * (divisor - 1))) {
        order.push_back(i);
      }
    }
    const float* score = scores.data_ptr<float>();
    Features features;
    features.kind = "learned";
    features.field = std::make_shared<EncoderField>(out.encoder, width, height, divisor);
    if (order.empty()) {  // nothing within the mask
      int channels = 0;
      for (const torch::Tensor& map : out.encoder) channels += static_cast<int>(map.size(1));
      features.descriptors.create(0, channels, CV_32F);
      return features;
    }
    KeepBestScored(order, score, config_.max_features);
    const torch::Tensor kept =
        keypoints.index_select(1, torch::tensor(order, torch::kInt64)).contiguous();

    // Descriptors at the kept keypoints only.
    const torch::Tensor descriptors =
        EncoderField::ScaledDescriptors(out.encoder, kept, width, height);

    // Copy out. Keypoints in the full image's pixels: centre of shrunk pixel u is full pixel d u +
    // (d - 1) / 2.
    const torch::Tensor points = (kept[0] * divisor + 0.5 * (divisor - 1)).contiguous();
    const float* uv = points.data_ptr<float>();
    const int channels = static_cast<int>(descriptors.size(1));
    features.descriptors.create(static_cast<int>(order.size()), channels, CV_32F);
    std::copy_n(descriptors.data_ptr<float>(), descriptors.numel(),
                features.descriptors.ptr<float>());
    for (std::size_t i = 0; i < order.size(); ++i) {
      features.keypoints.emplace_back(uv[2 * i], uv[2 * i + 1]);
      features.scores.push_back(score[order[i]]);
    }
    return features;
  }

  std::string name() const override { return "learned"; }

 private:
  LearnedExtractorConfig config_;
  std::filesystem::path model_;    // the model file, for messages
  mutable learned::UNet network_;  // forward() is not const in LibTorch
  int divisor_;                    // the image is shrunk by this for the network
};

}  // namespace

std::unique_ptr<FeatureExtractor> MakeLearnedExtractor(const LearnedExtractorConfig& config) {
  return std::make_unique<LearnedExtractor>(config);
}

void ExportLearnedModel(const std::filesystem::path& model, const std::filesystem::path& out) {
  learned::UNet network = learned::LoadModel(model);
  learned::ExportTorchScript(network, out);
}

}  // namespace vtrb::localization
