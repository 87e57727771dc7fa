#include "localization/learned/torchscript_extractor.h"

#include <torch/script.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <thread>

#include "localization/learned/network.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

/// The module's three outputs, checked.
struct ModuleOutputs {
  torch::Tensor keypoints;    // [1, 2, N]
  torch::Tensor descriptors;  // [1, C, h, w]
  torch::Tensor scores;       // [1, 1, h', w']
};

/// "[1, 2, 5] float32": a tensor's shape and type, for messages.
std::string Describe(const torch::Tensor& tensor) {
  std::ostringstream text;
  text << tensor.sizes() << ' ';
  if (tensor.scalar_type() == torch::kFloat32) {
    text << "float32";
  } else {
    text << tensor.dtype();
  }
  return text.str();
}

/// What LibTorch says went wrong: without the C++ backtrace it appends to its own errors, and of
/// the TorchScript interpreter's tracebacks only their last line, the error itself.
std::string Reason(const std::exception& error) {
  const auto* c10_error = dynamic_cast<const c10::Error*>(&error);
  std::string text = c10_error ? c10_error->what_without_backtrace() : error.what();
  if (text.find("\nTraceback of TorchScript") == std::string::npos) return text;
  text.erase(text.find_last_not_of(" \n") + 1);
  return text.substr(text.find_last_of('\n') + 1);
}

class TorchScriptExtractor : public FeatureExtractor {
 public:
  explicit TorchScriptExtractor(const TorchScriptExtractorConfig& config) : config_(config) {
    if (config.max_features < 1) throw InputError("features: field 'max_features' must be >= 1");
    std::error_code error;
    if (!std::filesystem::is_regular_file(config.model, error)) {
      throw InputError(Prefix() + "no such file");
    }
    try {
      module_ = torch::jit::load(config.model.string(), torch::kCPU);
    } catch (const c10::Error& load_error) {
      throw InputError(Prefix() + "not a TorchScript module: " + Reason(load_error));
    }
    if (!module_.find_method("forward")) throw InputError(Prefix() + "the module has no forward");
    module_.eval();
    // LibTorch's CPU threads (process-wide): as configured, else one per core.
    const int threads = config.threads > 0
                            ? config.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    torch::set_num_threads(threads);
  }

  Features Extract(const robot::RgbImage& image, const cv::Mat& mask) const override {
    if (image.width < 2 || image.height < 2 ||
        image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
      throw InputError(
          "torchscript features: an image under 2x2 pixels, or pixels that do not fill " +
          std::to_string(image.width) + "x" + std::to_string(image.height) + "x3");
    }
    CheckKeypointMask(image, mask);
    torch::InferenceMode inference;
    const ModuleOutputs out = Run(image);

    // Scores at the keypoints in the image and the mask; the best of them kept, in module order.
    const std::vector<int64_t> order = Candidates(out.keypoints, image, mask);
    Features features;
    features.kind = "torchscript";
    const int channels = static_cast<int>(out.descriptors.size(1));
    if (order.empty()) {
      features.descriptors.create(0, channels, CV_32F);
      return features;
    }
    const torch::Tensor index = torch::tensor(order, torch::kInt64);
    const torch::Tensor points = out.keypoints.index_select(2, index).transpose(1, 2);  // [1, n, 2]
    const torch::Tensor scores =
        learned::ReferenceSampleAt(out.scores, points, image.width, image.height).view({-1});
    const torch::Tensor candidate_scores = scores.contiguous();
    std::vector<int64_t> kept(static_cast<std::size_t>(candidate_scores.numel()));
    std::iota(kept.begin(), kept.end(), 0);
    KeepBestScored(kept, candidate_scores.data_ptr<float>(), config_.max_features);
    const torch::Tensor kept_index = torch::tensor(kept, torch::kInt64);
    const torch::Tensor kept_points = points.index_select(1, kept_index).contiguous();

    // Descriptors at the kept keypoints only: normalised, then over sqrt(C - 1).
    const torch::Tensor sampled =
        learned::ReferenceSampleAt(out.descriptors, kept_points, image.width, image.height);
    const torch::Tensor descriptors =
        (learned::ReferenceNormalised(sampled)[0].t() / std::sqrt(channels - 1.0)).contiguous();
    const torch::Tensor kept_scores = scores.index_select(0, kept_index).contiguous();

    const float* uv = kept_points.data_ptr<float>();
    const float* score = kept_scores.data_ptr<float>();
    features.descriptors.create(static_cast<int>(kept.size()), channels, CV_32F);
    std::copy_n(descriptors.data_ptr<float>(), descriptors.numel(),
                features.descriptors.ptr<float>());
    for (std::size_t i = 0; i < kept.size(); ++i) {
      features.keypoints.emplace_back(uv[2 * i], uv[2 * i + 1]);
      features.scores.push_back(score[i]);
    }
    return features;
  }

  std::string name() const override { return "torchscript"; }

 private:
  /// "torchscript features: model 'FILE': ", the start of every error about the model.
  std::string Prefix() const {
    return "torchscript features: model '" + config_.model.string() + "': ";
  }

  /// The module's outputs on `image`, checked against the interface.
  ModuleOutputs Run(const robot::RgbImage& image) const {
    const std::string size = std::to_string(image.width) + "x" + std::to_string(image.height);
    c10::IValue result;
    try {
      result =
          module_.forward({learned::ImageTensor(image.pixels.data(), image.width, image.height)});
    } catch (const std::exception& error) {
      throw InputError(Prefix() + "forward failed on a " + size + " image: " + Reason(error));
    }
    if (!result.isTuple() || result.toTupleRef().elements().size() != 3) {
      throw InputError(Prefix() + "forward must return a tuple of 3 tensors (keypoints, " +
                       "descriptors, scores), got " + result.tagKind() +
                       (result.isTuple()
                            ? " of " + std::to_string(result.toTupleRef().elements().size())
                            : std::string()));
    }
    const auto& elements = result.toTupleRef().elements();
    ModuleOutputs out;
    out.keypoints =
        Checked(elements[0], "keypoints", "[1, 2, N]", {{1, false}, {2, false}, {0, true}});
    out.descriptors = Checked(elements[1], "descriptors", "[1, C >= 2, h, w]",
                              {{1, false}, {2, true}, {1, true}, {1, true}});
    out.scores = Checked(elements[2], "scores", "[1, 1, h, w]",
                         {{1, false}, {1, false}, {1, true}, {1, true}});
    if (!torch::isfinite(out.keypoints).all().item<bool>()) {
      throw InputError(Prefix() + "keypoints must be finite, got NaN or infinity on a " + size +
                       " image");
    }
    return out;
  }

  /// One dimension of an output: exactly `size`, or at least `size`.
  struct Dim {
    int64_t size;
    bool at_least;
  };

  /// `value` as a contiguous float32 tensor of `dims`; else InputError saying which output is wrong
  /// and what it is.
  torch::Tensor Checked(const c10::IValue& value, const std::string& name, const char* shape,
                        const std::vector<Dim>& dims) const {
    const std::string wanted = Prefix() + name + " must be " + shape + " float32, got ";
    if (!value.isTensor()) throw InputError(wanted + "a " + value.tagKind());
    const torch::Tensor tensor = value.toTensor();
    bool ok = tensor.scalar_type() == torch::kFloat32 &&
              tensor.dim() == static_cast<int64_t>(dims.size());
    for (std::size_t i = 0; ok && i < dims.size(); ++i) {
      const int64_t size = tensor.size(static_cast<int64_t>(i));
      ok = dims[i].at_least ? size >= dims[i].size : size == dims[i].size;
    }
    if (!ok) throw InputError(wanted + Describe(tensor));
    return tensor.contiguous();
  }

  /// Indices of the keypoints ([1, 2, N]) whose nearest pixel is in the image and the mask.
  static std::vector<int64_t> Candidates(const torch::Tensor& keypoints,
                                         const robot::RgbImage& image, const cv::Mat& mask) {
    const int64_t count = keypoints.size(2);
    const float* u = keypoints.data_ptr<float>();
    const float* v = u + count;
    std::vector<int64_t> order;
    for (int64_t i = 0; i < count; ++i) {
      const long col = std::lround(u[i]);
      const long row = std::lround(v[i]);
      if (col >= 0 && row >= 0 && col < image.width && row < image.height &&
          InKeypointMask(mask, u[i], v[i])) {
        order.push_back(i);
      }
    }
    return order;
  }

  TorchScriptExtractorConfig config_;
  mutable torch::jit::Module module_;  // forward() is not const
};

}  // namespace

std::unique_ptr<FeatureExtractor> MakeTorchScriptExtractor(
    const TorchScriptExtractorConfig& config) {
  return std::make_unique<TorchScriptExtractor>(config);
}

}  // namespace vtrb::localization
