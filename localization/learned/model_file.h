#pragma once
// Model files of the learned features. Includes torch/torch.h: include it only from the
// learned-feature sources and their tests.

#include <filesystem>

#include "localization/learned/network.h"
#include "localization/learned/tensor_file.h"

namespace vtrb::localization::learned {

/// Writes `network` to `path` atomically: a tensor file (tensor_file.h) holding the tag
/// "vtrbench_model" = [magic, format version, width, input divisor] (int64) first, then every
/// parameter and buffer under its module path, floating-point tensors as float16 (the shipped model
/// is committed). The same network gives the same bytes.
void SaveModel(UNet& network, const std::filesystem::path& path);

/// Reads a model written by SaveModel, or the paper's published weights (a file written by
/// Python's torch.save: LoadReferenceWeights), in evaluation mode (float32). Throws
/// vtrb::InputError naming the file when it is missing, damaged, not a vtrbench model (a LibTorch
/// archive, as models before format 2 were, among them), of another format version, or lacks a
/// tensor of the network or has it with another shape.
UNet LoadModel(const std::filesystem::path& path);

/// The network's parameters and buffers by module path, each name after `prefix`, on the CPU
/// (floating-point ones as float16 when `half`): what model files and training checkpoints hold.
NamedTensors NetworkTensors(UNet& network, bool half, const std::string& prefix = "");

/// Copies the tensors that NetworkTensors names with `prefix` from `tensors` into `network`,
/// checking that each is there with the network's shape. `name` names the file in errors.
void LoadNetworkTensors(UNet& network, const std::map<std::string, torch::Tensor>& tensors,
                        const std::string& name, const std::string& prefix = "");

}  // namespace vtrb::localization::learned
