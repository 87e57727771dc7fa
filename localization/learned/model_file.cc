#include "localization/learned/model_file.h"

#include <sstream>

#include "localization/learned/reference_weights.h"
#include "localization/learned/torch_pickle.h"
#include "robot/atomic_file.h"
#include "robot/input_error.h"

namespace vtrb::localization::learned {
namespace {

constexpr int64_t kMagic = 0x56545242'554e4554;  // "VTRBUNET"
constexpr int64_t kFormatVersion = 1;
constexpr const char* kTag = "vtrbench_model";

/// Every parameter and buffer with its module path.
std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(UNet& network) {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  for (const auto& item : network->named_parameters())
    tensors.emplace_back(item.key(), item.value());
  for (const auto& item : network->named_buffers()) tensors.emplace_back(item.key(), item.value());
  return tensors;
}

}  // namespace

void WriteTensors(UNet& network, torch::serialize::OutputArchive& archive, bool half) {
  torch::NoGradGuard no_grad;
  for (const auto& [name, tensor] : NamedTensors(network)) {
    const torch::Tensor cpu = tensor.detach().to(torch::kCPU);
    archive.write(name, half && cpu.is_floating_point() ? cpu.to(torch::kHalf) : cpu,
                  /*is_buffer=*/true);
  }
}

void ReadTensors(UNet& network, torch::serialize::InputArchive& archive,
                 const std::filesystem::path& path) {
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : NamedTensors(network)) {
    torch::Tensor stored;
    if (!archive.try_read(name, stored, /*is_buffer=*/true)) {
      throw InputError("model file '" + path.string() + "': tensor '" + name + "' is missing");
    }
    if (stored.sizes() != tensor.sizes()) {
      std::ostringstream message;
      message << "model file '" << path.string() << "': tensor '" << name << "' has shape "
              << stored.sizes() << ", the network needs " << tensor.sizes();
      throw InputError(message.str());
    }
    tensor.copy_(stored.to(tensor.dtype()));
  }
}

void SaveModel(UNet& network, const std::filesystem::path& path) {
  torch::serialize::OutputArchive archive;
  archive.write(kTag,
                torch::tensor({kMagic, kFormatVersion, int64_t{network->width()},
                               int64_t{network->input_divisor()}}),
                /*is_buffer=*/true);
  WriteTensors(network, archive, /*half=*/true);
  std::ostringstream bytes;
  archive.save_to(bytes);
  WriteFileAtomically(path, bytes.str());
}

UNet LoadModel(const std::filesystem::path& path) {
  const std::string name = "model file '" + path.string() + "'";
  if (!std::filesystem::is_regular_file(path)) throw InputError(name + ": no such file");
  if (IsTorchSaveFile(path)) return LoadReferenceWeights(path);

  // The archive and its tag.
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const std::exception&) {
    // Not only c10::Error: LibTorch's unpickler throws std::out_of_range on some damaged records.
    throw InputError(name + ": not a LibTorch archive (corrupt or truncated)");
  }
  torch::Tensor tag;
  if (!archive.try_read(kTag, tag, /*is_buffer=*/true) || tag.numel() != 4 ||
      tag.scalar_type() != torch::kInt64 || tag[0].item<int64_t>() != kMagic) {
    throw InputError(name + ": not a vtrbench model (no '" + kTag + "' tag)");
  }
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

  // The network of that width with the stored tensors.
  UNet network(static_cast<int>(width), static_cast<int>(divisor));
  try {
    ReadTensors(network, archive, path);
  } catch (const c10::Error& error) {
    throw InputError(name + ": unreadable tensor (" + std::string(error.what_without_backtrace()) +
                     ")");
  }
  network->eval();
  return network;
}

}  // namespace vtrb::localization::learned
