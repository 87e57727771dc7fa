#include "robot/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace vtrb {

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  // A temporary name unique to this process and call.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temporary = path;
  temporary += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);

  // Write and flush the temporary file.
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error(path.string() + ": write failed");
    }
  }

  // Move it over the destination in one step.
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error(path.string() + ": cannot rename temporary file into place");
  }
}

StreamedFile::StreamedFile(std::filesystem::path path) : path_(std::move(path)) {
  out_.open(partial_path(), std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(partial_path().string() + ": cannot open for writing");
}

std::filesystem::path StreamedFile::partial_path() const {
  std::filesystem::path partial = path_;
  partial += ".partial";
  return partial;
}

void StreamedFile::Flush() {
  if (committed_) throw std::logic_error(path_.string() + ": flushed after it was committed");
  out_.flush();
  if (!out_) throw std::runtime_error(partial_path().string() + ": write failed");
}

void StreamedFile::Commit() {
  // Everything on disk and the file closed, then moved over the destination in one step.
  Flush();
  out_.close();
  if (!out_) throw std::runtime_error(partial_path().string() + ": close failed");
  committed_ = true;
  std::error_code error;
  std::filesystem::rename(partial_path(), path_, error);
  if (error)
    throw std::runtime_error(path_.string() + ": cannot rename the partial file into place");
}

}  // namespace vtrb
