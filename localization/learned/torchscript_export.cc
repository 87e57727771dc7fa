#include "localization/learned/torchscript_export.h"

#include <torch/script.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <utility>

#include "robot/util/atomic_file.h"

namespace vtrb::localization::learned {
namespace {

// The blocks every stage shares, in TorchScript. Batch normalisation always uses the running
// statistics (training=False): the module is an inference export. `resize` leaves a map already
// at the size untouched, as DenseDescriptors does.
constexpr const char* kBlocks = R"(
def conv_bn_relu(self, x: Tensor, weight: Tensor, gamma: Tensor, beta: Tensor, mean: Tensor,
                 var: Tensor) -> Tensor:
    x = torch.conv2d(x, weight, None, [1, 1], [1, 1])
    return torch.relu(torch.batch_norm(x, gamma, beta, mean, var, False, 0.1, 1e-05, True))

def resize(self, x: Tensor, height: int, width: int, align_corners: bool) -> Tensor:
    if x.size(2) == height and x.size(3) == width:
        return x
    return torch.upsample_bilinear2d(x, [height, width], align_corners, None, None)

def window_keypoints(self, logits: Tensor) -> Tensor:
    n = self.window
    batch = logits.size(0)
    rows = logits.size(2) // n
    cols = logits.size(3) // n
    windows = logits.reshape([batch, rows, n, cols, n]).permute([0, 1, 3, 2, 4])
    weights = torch.softmax(windows.reshape([batch, rows * cols, n * n]), -1)
    offset = torch.arange(n, dtype=logits.dtype, device=logits.device)
    origin_u = torch.arange(0, cols * n, n, dtype=logits.dtype,
                            device=logits.device).repeat([rows])
    origin_v = torch.arange(0, rows * n, n, dtype=logits.dtype,
                            device=logits.device).repeat_interleave(cols)
    u = origin_u.unsqueeze(1) + offset.repeat([n]).unsqueeze(0)
    v = origin_v.unsqueeze(1) + offset.repeat_interleave(n).unsqueeze(0)
    return torch.stack([(weights * u).sum(-1), (weights * v).sum(-1)], 1)
)";

// The network at full resolution: the input divisor's pooling, the keypoint block, the keypoints
// mapped back to the input's pixels and the dense maps resized to its size.
constexpr const char* kForward = R"(
def forward(self, image: Tensor) -> Tuple[Tensor, Tensor, Tensor]:
    assert image.dim() == 4 and image.size(1) == 3, "image: [1, 3, H, W] RGB expected"
    d = self.input_divisor
    height = image.size(2)
    width = image.size(3)
    side = self.window * d
    whole_windows = height % side == 0 and width % side == 0
    assert whole_windows, "image sides must be multiples of {}".format(side)
    x = image
    if d > 1:
        x = torch.avg_pool2d(image, [d, d])
    maps = self.encoder(x)
    keypoints = self.window_keypoints(self.keypoint_decoder(maps)) * d + 0.5 * (d - 1)
    descriptors = torch.cat([self.resize(m, height, width, False) for m in maps], 1)
    scores = self.resize(torch.sigmoid(self.score_decoder(maps)), height, width, False)
    return keypoints, descriptors, scores
)";

/// A module path as an attribute name: "encoder0.layers.0.weight" -> "encoder0_layers_0_weight".
std::string FlatName(std::string name) {
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

/// TorchScript statements applying the DoubleConv at (flat) `prefix` to `x`: its layers 0 and 3
/// are the convolutions, 1 and 4 their batch normalisations.
std::string DoubleConvSource(const std::string& prefix) {
  std::string source;
  for (const auto& [conv, norm] : {std::pair{0, 1}, std::pair{3, 4}}) {
    const std::string c = "self." + prefix + "_layers_" + std::to_string(conv) + "_";
    const std::string b = "self." + prefix + "_layers_" + std::to_string(norm) + "_";
    source += "    x = self.conv_bn_relu(x, " + c + "weight, " + b + "weight, " + b + "bias, " + b +
              "running_mean, " + b + "running_var)\n";
  }
  return source;
}

/// `encoder(image) -> List[Tensor]`: the five encoder maps, finest first, computed in the
/// channels-last layout as UNet::forward does (TorchScript in C++ has no torch.channels_last).
std::string EncoderSource() {
  std::string source = "def encoder(self, x: Tensor) -> List[Tensor]:\n";
  source += "    x = x.contiguous(memory_format=" +
            std::to_string(static_cast<int>(torch::MemoryFormat::ChannelsLast)) + ")\n";
  source += "    maps: List[Tensor] = []\n";
  for (int i = 0; i < 5; ++i) {
    if (i > 0) source += "    x = torch.max_pool2d(x, [2, 2])\n";
    source += DoubleConvSource("encoder" + std::to_string(i));
    source += "    maps.append(x)\n";
  }
  return source + "    return maps\n";
}

/// `name(maps) -> Tensor`: the Decoder registered as `name`, giving [B, 1, h, w] logits.
std::string DecoderSource(const std::string& name) {
  std::string source = "def " + name + "(self, maps: List[Tensor]) -> Tensor:\n    x = maps[4]\n";
  for (int i = 0; i < 4; ++i) {
    const std::string skip = "maps[" + std::to_string(3 - i) + "]";
    source += "    x = torch.cat([self.resize(x, " + skip + ".size(2), " + skip +
              ".size(3), True), " + skip + "], 1)\n";
    source += DoubleConvSource(name + "_steps_" + std::to_string(i));
  }
  return source + "    return torch.conv2d(x, self." + name + "_head_weight, self." + name +
         "_head_bias)\n";
}

/// A tensor as the module stores it: float32 on the CPU, without autograd (VT&R3 runs the module
/// without a NoGradGuard), not sharing the network's storage, and in its memory layout: the
/// convolution weights stay channels-last, so that the module computes as the network does.
torch::Tensor Stored(const torch::Tensor& tensor) {
  return tensor.detach().to(torch::kCPU, torch::kFloat32).clone(torch::MemoryFormat::Preserve);
}

}  // namespace

void ExportTorchScript(UNet& network, const std::filesystem::path& path) {
  torch::jit::Module module("VtrbenchLearnedFeatures");
  // "training" lets callers' module.eval() and module.train() work; forward ignores it.
  module.register_attribute("training", c10::BoolType::get(), false);
  module.register_attribute("width", c10::IntType::get(), int64_t{network->width()});
  module.register_attribute("input_divisor", c10::IntType::get(),
                            int64_t{network->input_divisor()});
  module.register_attribute("window", c10::IntType::get(), int64_t{kWindow});
  for (const auto& item : network->named_parameters()) {
    module.register_parameter(FlatName(item.key()), Stored(item.value()), /*is_buffer=*/false);
  }
  // Batch normalisation's running statistics; its integer batch counts only matter in training.
  for (const auto& item : network->named_buffers()) {
    if (item.value().is_floating_point()) {
      module.register_buffer(FlatName(item.key()), Stored(item.value()));
    }
  }
  module.define(std::string(kBlocks) + EncoderSource() + DecoderSource("keypoint_decoder") +
                DecoderSource("score_decoder") + kForward);

  std::ostringstream bytes;
  module.save(bytes);
  WriteFileAtomically(path, bytes.str());
}

}  // namespace vtrb::localization::learned
