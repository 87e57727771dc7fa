#pragma once

#include <filesystem>
#include <fstream>
#include <string_view>

namespace vtrb {

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so that a
/// reader never sees a half-written file and a killed writer leaves the previous file intact.
/// Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// A file written piece by piece while the work that produces it runs. The bytes go to
/// `path` + ".partial" and reach the disk at each Flush(), so that a reader can follow the work and
/// a crash or a kill keeps what was flushed. Commit() flushes and renames the partial file to
/// `path` in one step: `path` itself only ever holds a whole file. A StreamedFile destroyed without
/// Commit() (an exception, a failed run) leaves the partial file in place. Formats as std::ostream.
class StreamedFile {
 public:
  /// Opens (truncates) `path` + ".partial". Throws std::runtime_error naming it on failure.
  explicit StreamedFile(std::filesystem::path path);

  /// Appends `value` as std::ostream formats it (default precision, 6 significant digits).
  template <typename T>
  StreamedFile& operator<<(const T& value) {
    out_ << value;
    return *this;
  }

  /// Writes what was appended since the last flush to the partial file. Throws on a write error.
  void Flush();

  /// Flushes, closes and renames the partial file to the final path. Throws on failure; once
  /// committed, nothing more can be appended.
  void Commit();

  /// The path of the partial file while it is written.
  std::filesystem::path partial_path() const;

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace vtrb
