#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace vtrb {

/// Writes `bytes` to `path` through a temporary file in the same directory
/// (`path`.tmp.HOST.PID.N), then
/// fsyncs and closes it, checking both, renames it over `path` and fsyncs the folder: a reader
/// never sees a half-written file, a killed writer or a full disk leaves the previous file intact,
/// and a file once renamed survives a power cut. Throws std::runtime_error naming the path on
/// failure (the temporary file is removed).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// The whole of the file `path`, byte for byte. Throws vtrb::InputError naming it by `name` (empty:
/// its path) when it is missing, not a regular file or unreadable.
std::string ReadFileBytes(const std::filesystem::path& path, const std::string& name = "");

/// Removes, under `dir` and its subfolders, the temporary files of WriteFileAtomically that
/// writers on this machine which no longer run left behind (killed before their rename); those of
/// other machines sharing the folder stay. Returns how many it removed; a missing folder has none.
int RemoveStrayTemporaries(const std::filesystem::path& dir);

/// A file written piece by piece while the work that produces it runs. The bytes go to
/// `path` + ".partial" and reach the file at each Flush() (the operating system's, not fsynced:
/// that is Commit()'s), so that a reader can follow the work and
/// a crash or a kill keeps what was flushed. Commit() flushes and renames the partial file to
/// `path` in one step: `path` itself only ever holds a whole file. A StreamedFile destroyed without
/// Commit() (an exception, a failed run) leaves the partial file in place. Commit() fsyncs the file
/// before the rename and the folder after it. Formats as std::ostream.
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
