// libFuzzer target: vtrb::localization::learned::LoadDataset on arbitrary bytes, split into the
// three files of a dataset's index that it parses: dataset.json, pairs_train.csv and
// pairs_validation.csv, in that order, separated by lines "---". All three at once, because the
// pair lists are checked against dataset.json's frame count; a part left out is a missing file.
// The frames' images are not read by LoadDataset, so there are none.

#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "localization/learned/dataset.h"
#include "robot/util/input_error.h"

namespace {

constexpr std::array<const char*, 3> kFiles = {"dataset.json", "pairs_train.csv",
                                               "pairs_validation.csv"};

/// A dataset folder of this process's own.
const std::filesystem::path& DatasetDir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("vtrbench_fuzz_" + std::to_string(::getpid())) / "dataset";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// The input's parts: up to three, split at the separators (the last keeps any further ones).
std::vector<std::string_view> Parts(std::string_view input) {
  static constexpr std::string_view kSeparator = "\n---\n";
  std::vector<std::string_view> parts;
  std::size_t end;
  while (parts.size() + 1 < kFiles.size() && (end = input.find(kSeparator)) != input.npos) {
    parts.push_back(input.substr(0, end));
    input.remove_prefix(end + kSeparator.size());
  }
  parts.push_back(input);
  return parts;
}

/// Writes the input's parts into the folder's files; removes those of the parts it lacks.
void WriteParts(std::string_view input) {
  const std::vector<std::string_view> parts = Parts(input);
  for (std::size_t i = 0; i < kFiles.size(); ++i) {
    const std::filesystem::path file = DatasetDir() / kFiles[i];
    if (i < parts.size()) {
      std::ofstream(file, std::ios::binary | std::ios::trunc) << parts[i];
    } else {
      std::filesystem::remove(file);
    }
  }
}

/// Whether the error is one line naming one of the index's files.
bool NamesAFile(const std::string& what) {
  if (what.find('\n') != std::string::npos) return false;
  for (const char* name : kFiles) {
    if (what.find((DatasetDir() / name).string()) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  WriteParts(std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    vtrb::localization::learned::LoadDataset(DatasetDir());
  } catch (const vtrb::InputError& e) {
    if (!NamesAFile(e.what())) {
      throw std::logic_error(std::string("input error not one line naming a file: ") + e.what());
    }
  }
  return 0;
}
