#pragma once
// Model files of the learned features. Includes torch/torch.h: include it only from the
// learned-feature sources and their tests.

#include <filesystem>

#include "localization/learned/network.h"

namespace vtrb::localization::learned {

/// Writes `network` to `path` atomically: a LibTorch archive holding the tag
/// "vtrbench_model" = [magic, format version, width, input divisor] (int64) and every parameter and
/// buffer under its module path, floating-point tensors stored as float16 (the shipped model is
/// committed).
void SaveModel(UNet& network, const std::filesystem::path& path);

/// Reads a model written by SaveModel, or the paper's published weights (a file written by
/// Python's torch.save: LoadReferenceWeights), in evaluation mode (float32). Throws
/// vtrb::InputError naming the file when it is missing, not a LibTorch archive, not a vtrbench
/// model, of another format version, or lacks a tensor of the network or has it with another
/// shape.
UNet LoadModel(const std::filesystem::path& path);

/// Writes the network's tensors into `archive` (float16 when `half`) and reads them back,
/// checking names and shapes; shared by model files and training checkpoints.
void WriteTensors(UNet& network, torch::serialize::OutputArchive& archive, bool half);
void ReadTensors(UNet& network, torch::serialize::InputArchive& archive,
                 const std::filesystem::path& path);

}  // namespace vtrb::localization::learned
