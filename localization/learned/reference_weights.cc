#include "localization/learned/reference_weights.h"

#include <set>
#include <sstream>
#include <vector>

#include "localization/learned/torch_pickle.h"
#include "robot/util/check.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

/// One DoubleConv of the reference and where it sits in ours. `skip` is the number of skip
/// channels that come first in the reference's concatenation (decoder steps only, else 0).
struct Block {
  std::string reference;  // e.g. "down1.maxpool_conv.1.double_conv"
  std::string ours;       // e.g. "encoder1.layers"
  int64_t in = 0;         // input channels of its first convolution
  int64_t out = 0;        // output channels of both
  int64_t skip = 0;
};

/// A 1x1 head: reference "outc_pts.conv", ours "keypoint_decoder.head".
struct Head {
  std::string reference;
  std::string ours;
};

std::vector<Block> Blocks(int width) {
  const int64_t m = width;
  std::vector<Block> blocks = {{"inc.double_conv", "encoder0.layers", 3, m}};
  for (int i = 1; i <= 4; ++i) {
    blocks.push_back({"down" + std::to_string(i) + ".maxpool_conv.1.double_conv",
                      "encoder" + std::to_string(i) + ".layers", m << (i - 1), m << i});
  }
  for (const auto& [suffix, decoder] :
       {std::pair{"_pts", "keypoint_decoder"}, std::pair{"_score", "score_decoder"}}) {
    for (int step = 0; step < 4; ++step) {
      const int64_t skip = m << (3 - step);
      blocks.push_back({"up" + std::to_string(step + 1) + suffix + ".conv.double_conv",
                        std::string(decoder) + ".steps." + std::to_string(step) + ".layers",
                        (m << (4 - step)) + skip, skip, skip});
    }
  }
  return blocks;
}

std::vector<Head> Heads() {
  return {{"outc_pts.conv", "keypoint_decoder.head"}, {"outc_score.conv", "score_decoder.head"}};
}

/// The reference's tensor names and shapes at first layer `width`, from arithmetic alone (a file
/// is checked against them before a network of its width is built).
std::map<std::string, std::vector<int64_t>> ReferenceShapes(int width) {
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const Block& block : Blocks(width)) {
    for (const int conv : {0, 3}) {
      const std::string name = block.reference + "." + std::to_string(conv);
      const std::string norm = block.reference + "." + std::to_string(conv + 1);
      shapes[name + ".weight"] = {block.out, conv == 0 ? block.in : block.out, 3, 3};
      shapes[name + ".bias"] = {block.out};
      for (const char* field : {"weight", "bias", "running_mean", "running_var"}) {
        shapes[norm + "." + field] = {block.out};
      }
      shapes[norm + ".num_batches_tracked"] = {};
    }
  }
  for (const Head& head : Heads()) {
    shapes[head.reference + ".weight"] = {1, width, 1, 1};
    shapes[head.reference + ".bias"] = {1};
  }
  return shapes;
}

/// The reference's convolution weight from ours: input channels back to (skip, upsampled).
torch::Tensor ReferenceOrder(const torch::Tensor& weight, int64_t skip) {
  if (skip == 0) return weight;
  const int64_t upsampled = weight.size(1) - skip;
  return torch::cat({weight.narrow(1, upsampled, skip), weight.narrow(1, 0, upsampled)}, 1);
}

/// Ours from the reference's: input channels from (skip, upsampled) to (upsampled, skip).
torch::Tensor OurOrder(const torch::Tensor& weight, int64_t skip) {
  if (skip == 0) return weight;
  return torch::cat({weight.narrow(1, skip, weight.size(1) - skip), weight.narrow(1, 0, skip)}, 1);
}

/// The state dict's tensors without a DataParallel `module.` prefix.
std::map<std::string, torch::Tensor> WithoutModulePrefix(std::map<std::string, torch::Tensor> in) {
  const std::string prefix = "module.";
  for (const auto& [name, tensor] : in) {
    if (name.rfind(prefix, 0) != 0) return in;
  }
  std::map<std::string, torch::Tensor> out;
  for (auto& [name, tensor] : in) out[name.substr(prefix.size())] = std::move(tensor);
  return out;
}

/// Checks that `dict` holds exactly the names and shapes of `expected`, naming what differs.
void CheckNamesAndShapes(const std::map<std::string, torch::Tensor>& dict,
                         const std::map<std::string, std::vector<int64_t>>& expected,
                         const std::string& file, int width) {
  const std::string where =
      file + " (read as the paper's UNet of first layer " + std::to_string(width) + ")";
  for (const auto& [name, shape] : expected) {
    const auto found = dict.find(name);
    if (found == dict.end()) throw InputError(where + ": tensor '" + name + "' is missing");
    if (found->second.sizes() != c10::IntArrayRef(shape)) {
      std::ostringstream message;
      message << where << ": tensor '" << name << "' has shape " << found->second.sizes()
              << ", the network needs " << c10::IntArrayRef(shape);
      throw InputError(message.str());
    }
  }
  for (const auto& [name, tensor] : dict) {
    if (!expected.count(name)) throw InputError(where + ": unexpected tensor '" + name + "'");
  }
}

}  // namespace

std::map<std::string, torch::Tensor> ReferenceStateDict(UNet& network) {
  VTRB_CHECK(network->input_divisor() == 1);
  torch::NoGradGuard no_grad;
  std::map<std::string, torch::Tensor> ours;
  for (const auto& item : network->named_parameters()) ours[item.key()] = item.value().detach();
  for (const auto& item : network->named_buffers()) ours[item.key()] = item.value().detach();

  std::map<std::string, torch::Tensor> out;
  for (const Block& block : Blocks(network->width())) {
    for (const int conv : {0, 3}) {
      const std::string from = block.ours + "." + std::to_string(conv);
      const std::string norm = block.ours + "." + std::to_string(conv + 1);
      const std::string to = block.reference + "." + std::to_string(conv);
      const std::string to_norm = block.reference + "." + std::to_string(conv + 1);
      const torch::Tensor weight = ours.at(from + ".weight");
      out[to + ".weight"] = ReferenceOrder(weight, conv == 0 ? block.skip : 0).contiguous();
      out[to + ".bias"] = torch::zeros({weight.size(0)});
      for (const char* field :
           {"weight", "bias", "running_mean", "running_var", "num_batches_tracked"}) {
        out[to_norm + "." + field] = ours.at(norm + "." + field).contiguous();
      }
    }
  }
  for (const Head& head : Heads()) {
    out[head.reference + ".weight"] = ours.at(head.ours + ".weight").contiguous();
    out[head.reference + ".bias"] = ours.at(head.ours + ".bias").contiguous();
  }
  return out;
}

UNet LoadReferenceWeights(const std::filesystem::path& path) {
  const std::string file = "model file '" + path.string() + "'";
  const std::map<std::string, torch::Tensor> dict = WithoutModulePrefix(ReadTorchStateDict(path));
  const auto first = dict.find("inc.double_conv.0.weight");
  if (first == dict.end() || first->second.dim() != 4 || first->second.size(1) != 3 ||
      first->second.size(0) < 1 || first->second.size(0) > 256) {
    throw InputError(file + ": not the paper's UNet (no 'inc.double_conv.0.weight' of shape " +
                     "[m, 3, 3, 3], m in [1, 256], to take the first layer's width from)");
  }
  const int width = static_cast<int>(first->second.size(0));
  CheckNamesAndShapes(dict, ReferenceShapes(width), file, width);
  UNet network(width, 1);

  torch::NoGradGuard no_grad;
  std::map<std::string, torch::Tensor> ours;
  for (const auto& item : network->named_parameters()) ours[item.key()] = item.value();
  for (const auto& item : network->named_buffers()) ours[item.key()] = item.value();
  const auto set = [&](const std::string& name, const torch::Tensor& value) {
    torch::Tensor& target = ours.at(name);
    target.copy_(value.to(target.scalar_type()));
  };
  for (const Block& block : Blocks(width)) {
    for (const int conv : {0, 3}) {
      const std::string from = block.reference + "." + std::to_string(conv);
      const std::string from_norm = block.reference + "." + std::to_string(conv + 1);
      const std::string norm = block.ours + "." + std::to_string(conv + 1);
      set(block.ours + "." + std::to_string(conv) + ".weight",
          OurOrder(dict.at(from + ".weight").to(torch::kFloat32), conv == 0 ? block.skip : 0));
      for (const char* field : {"weight", "bias", "running_var", "num_batches_tracked"}) {
        set(norm + "." + field, dict.at(from_norm + "." + field));
      }
      // The convolution's bias, folded into the batch norm that follows it.
      set(norm + ".running_mean", dict.at(from_norm + ".running_mean").to(torch::kFloat32) -
                                      dict.at(from + ".bias").to(torch::kFloat32));
    }
  }
  for (const Head& head : Heads()) {
    set(head.ours + ".weight", dict.at(head.reference + ".weight"));
    set(head.ours + ".bias", dict.at(head.reference + ".bias"));
  }
  network->eval();
  return network;
}

}  // namespace vtrb::localization::learned
