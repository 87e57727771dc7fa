#include "localization/learned/model_file.h"

#include <array>
#include <sstream>

#include "localization/learned/reference_weights.h"
#include "localization/learned/torch_pickle.h"
#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

constexpr int64_t kMagic = 0x56545242'554e4554;  // "VTRBUNET"
// 1: a LibTorch archive (no longer read); 2: a tensor file.
constexpr int64_t kFormatVersion = 2;
constexpr const char* kTag = "vtrbench_model";

/// Every parameter and buffer with its module path.
std::vector<std::pair<std::string, torch::Tensor>> ModuleTensors(UNet& network) {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  for (const auto& item : network->named_parameters())
    tensors.emplace_back(item.key(), item.value());
  for (const auto& item : network->named_buffers()) tensors.emplace_back(item.key(), item.value());
  return tensors;
}

/// Elements in the parameters and buffers of a network of `width`: a quadratic in the width (every
/// channel count is a multiple of it or fixed), so it is found through widths 1, 2 and 3 without
/// building the network asked for, which a damaged tag could make gigabytes large.
int64_t NetworkElements(int64_t width) {
  static const std::array<int64_t, 3> counts = [] {
    std::array<int64_t, 3> n{};
    for (int w = 1; w <= 3; ++w) {
      UNet network(w, 1);
      for (const auto& [name, tensor] : ModuleTensors(network)) n[w - 1] += tensor.numel();
    }
    return n;
  }();
  // Newton's form through (1, n0), (2, n1), (3, n2).
  const int64_t d1 = counts[1] - counts[0], d2 = counts[2] - 2 * counts[1] + counts[0];
  return counts[0] + (width - 1) * d1 + (width - 1) * (width - 2) / 2 * d2;
}

}  // namespace

NamedTensors NetworkTensors(UNet& network, bool half, const std::string& prefix) {
  torch::NoGradGuard no_grad;
  NamedTensors tensors;
  for (const auto& [name, tensor] : ModuleTensors(network)) {
    const torch::Tensor cpu = tensor.detach().to(torch::kCPU);
    tensors.emplace_back(prefix + name,
                         half && cpu.is_floating_point() ? cpu.to(torch::kHalf) : cpu);
  }
  return tensors;
}

void LoadNetworkTensors(UNet& network, const std::map<std::string, torch::Tensor>& tensors,
                        const std::string& name, const std::string& prefix) {
  torch::NoGradGuard no_grad;
  for (auto& [tensor_name, tensor] : ModuleTensors(network)) {
    const auto stored = tensors.find(prefix + tensor_name);
    if (stored == tensors.end()) {
      throw InputError(name + ": tensor '" + prefix + tensor_name + "' is missing");
    }
    if (stored->second.sizes() != tensor.sizes() ||
        stored->second.is_floating_point() != tensor.is_floating_point()) {
      std::ostringstream message;
      message << name << ": tensor '" << prefix << tensor_name << "' is " << stored->second.dtype()
              << " of shape " << stored->second.sizes() << ", the network needs " << tensor.dtype()
              << " of " << tensor.sizes();
      throw InputError(message.str());
    }
    tensor.copy_(stored->second.to(tensor.dtype()));
  }
}

void SaveModel(UNet& network, const std::filesystem::path& path) {
  NamedTensors tensors = {{kTag, torch::tensor({kMagic, kFormatVersion, int64_t{network->width()},
                                                int64_t{network->input_divisor()}})}};
  for (auto& item : NetworkTensors(network, /*half=*/true)) tensors.push_back(std::move(item));
  WriteFileAtomically(path, EncodeTensorFile(tensors));
}

UNet LoadModel(const std::filesystem::path& path) {
  const std::string name = "model file '" + path.string() + "'";
  const std::string bytes = ReadFileBytes(path, name);
  if (!IsTensorFile(bytes)) {
    if (IsTorchSaveFile(path)) return LoadReferenceWeights(path);
    if (bytes.substr(0, 4) == std::string_view("PK\3\4", 4)) {
      throw InputError(name +
                       ": a LibTorch archive, not a vtrbench model file (format 1 models were "
                       "LibTorch archives: retrain, or re-save with that vtrbench; a TorchScript "
                       "module runs with features: torchscript)");
    }
    throw InputError(name + ": not a vtrbench model file (no magic)");
  }

  // The tag.
  const std::map<std::string, torch::Tensor> tensors = DecodeTensorFile(bytes, name);
  const auto found = tensors.find(kTag);
  if (found == tensors.end() || found->second.numel() != 4 ||
      found->second.scalar_type() != torch::kInt64 || found->second[0].item<int64_t>() != kMagic) {
    throw InputError(name + ": not a vtrbench model (no '" + kTag + "' tag)");
  }
  const torch::Tensor& tag = found->second;
  if (tag[1].item<int64_t>() != kFormatVersion) {
    throw InputError(name + ": format version " + std::to_string(tag[1].item<int64_t>()) +
                     ", this build reads version " + std::to_string(kFormatVersion));
  }
  const int64_t width = tag[2].item<int64_t>();
  if (width < 1 || width > 256) {
    throw InputError(name + ": width " + std::to_string(width) + " is outside [1, 256]");
  }
  const int64_t divisor = tag[3].item<int64_t>();
  if (divisor != 1 && divisor != 2) {
    throw InputError(name + ": input divisor " + std::to_string(divisor) + " is not 1 or 2");
  }

  // The network of that width with the stored tensors, once the file holds as many elements.
  int64_t elements = -tag.numel();
  for (const auto& [tensor_name, tensor] : tensors) elements += tensor.numel();
  if (elements != NetworkElements(width)) {
    throw InputError(name + ": holds " + std::to_string(elements) +
                     " elements, a network of width " + std::to_string(width) + " has " +
                     std::to_string(NetworkElements(width)));
  }
  UNet network(static_cast<int>(width), static_cast<int>(divisor));
  LoadNetworkTensors(network, tensors, name);
  network->eval();
  return network;
}

}  // namespace vtrb::localization::learned
