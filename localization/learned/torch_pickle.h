#pragma once
// Reads state dicts written by Python's torch.save, which LibTorch's torch::pickle_load cannot: it
// rejects the OrderedDict of a state dict, instances of Python classes and numpy values. Includes
// LibTorch headers: include it only from the learned-feature sources and their tests.

#include <torch/types.h>

#include <filesystem>
#include <map>
#include <string>

namespace vtrb::localization::learned {

/// The tensors of a state dict saved by Python's torch.save (zip format, torch >= 1.6), by name,
/// with the dtype they were stored with (float32, float16, bfloat16, float64, int64, int32, int16,
/// int8, uint8, bool). Each tensor owns its memory (views that shared a storage in Python are
/// copies), on the CPU whatever device the file names. `path`'s top-level object is either a dict
/// whose values are all tensors (a bare state dict, `torch.save(model.state_dict(), path)`) or a
/// dict with a "model_state_dict" entry that is such a dict (a training checkpoint). Everything
/// else in the file (optimizer state, numpy values, instances of Python classes) is parsed but
/// ignored; no Python code runs.
///
/// Throws vtrb::InputError naming the file when it is missing or unreadable, not a zip archive, in
/// the legacy (pre-1.6) torch.save format, written on a big-endian machine, holds a malformed
/// pickle, a top-level object of neither shape, a storage of an unsupported dtype, or a tensor
/// whose storage record is missing or too small for its size, stride and offset.
std::map<std::string, torch::Tensor> ReadTorchStateDict(const std::filesystem::path& path);

/// Whether `path` was written by Python's torch.save rather than by LibTorch: the legacy format
/// (a pickle, from its first byte), or a zip archive (its directory checked as ReadTorchStateDict
/// checks it) with a data.pkl record and no TorchScript constants, which LibTorch archives have.
/// False for anything else, unreadable files included.
bool IsTorchSaveFile(const std::filesystem::path& path);

}  // namespace vtrb::localization::learned
