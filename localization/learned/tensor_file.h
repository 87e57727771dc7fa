#pragma once
// vtrbench's file of named tensors: model files and training checkpoints. Includes torch/torch.h:
// include it only from the learned-feature sources and their tests.
//
// Our own format rather than LibTorch's archive: LibTorch's unpickler sizes its tables by numbers
// in the file before checking them (a damaged checkpoint asked for 15.6 GB) and its TorchScript
// type parser crashes on some damaged archives, so no file of ours goes through it. Every byte
// here is read with its bounds checked, after a checksum over the whole file.
//
// Layout, little-endian:
//
// | bytes | field                                                                    |
// |-------|--------------------------------------------------------------------------|
// | 8     | magic "VTRBTNSR"                                                         |
// | 4     | format version, 1                                                        |
// | 4     | number of tensors                                                        |
// | ...   | per tensor: name length (2), name (1 to 1024 bytes, no NUL), dtype (1:   |
// |       | 1 float32, 2 float16, 3 float64, 4 int64), dimensions (1: 0 to 8), each  |
// |       | dimension's size (8), then the elements, row-major                      |
// | 8     | FNV-1a 64 of every byte before it                                        |

#include <torch/torch.h>

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vtrb::localization::learned {

/// Tensors by name, in the order they are written.
using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

/// The file's bytes for `tensors` (copied to the CPU; contiguous, in their dtype). Throws
/// std::invalid_argument on a name that does not fit the format, a repeated name or a dtype other
/// than float32, float16, float64 and int64.
std::string EncodeTensorFile(const NamedTensors& tensors);

/// True when `bytes` start with the format's magic.
bool IsTensorFile(std::string_view bytes);

/// The tensors of a file's bytes, by name (CPU tensors that own their data). `name` is how errors
/// name the file ("model file 'PATH'"). Throws vtrb::InputError, naming it and the byte offset,
/// when the bytes are not such a file, are truncated, fail the checksum, or hold a field out of its
/// range or a name twice.
std::map<std::string, torch::Tensor> DecodeTensorFile(std::string_view bytes,
                                                      const std::string& name);

}  // namespace vtrb::localization::learned
