#include "robot/util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "robot/util/input_error.h"

namespace vtrb {

namespace {

/// Throws std::runtime_error "PATH: WHAT: strerror(errno)".
[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  const int error = errno;
  throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(error));
}

/// Makes a rename or a new file in `dir` durable: fsyncs the folder itself.
void SyncFolder(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) Fail(dir, "cannot open the folder to sync it");
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: it cannot be synced
  const int error = errno;
  ::close(fd);
  errno = error;
  if (!synced) Fail(dir, "cannot sync the folder");
}

/// This machine's name with only [A-Za-z0-9_-] ('_' for the rest), for temporary file names:
/// writers on other machines that share a folder (cluster file systems) keep their files.
const std::string& HostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    ::gethostname(name, sizeof(name) - 1);
    std::string out = name[0] != '\0' ? name : "host";
    for (char& c : out) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
    }
    return out;
  }();
  return tag;
}

/// fsyncs and closes `fd`, checking both (a network file system may report a full disk only
/// then); returns false with errno set on failure.
bool SyncAndClose(int fd) {
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const int saved = errno;
  const bool closed = ::close(fd) == 0;
  if (!synced) errno = saved;
  return synced && closed;
}

/// Whether `name` is a temporary file of WriteFileAtomically on this machine
/// ("NAME.tmp.HOST.PID.N"), and its writer's PID.
bool TemporaryPid(const std::string& name, long& pid) {
  static const std::regex pattern(R"(.+\.tmp\.([A-Za-z0-9_-]+)\.([0-9]{1,10})\.([0-9]{1,10}))");
  std::smatch match;
  if (!std::regex_match(name, match, pattern) || match[1] != HostTag()) return false;
  pid = std::stol(match[2]);
  return pid > 0;
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  // A temporary name unique to this process and call.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temporary = path;
  temporary +=
      ".tmp." + HostTag() + "." + std::to_string(::getpid()) + "." + std::to_string(counter++);

  // Write the temporary file, sync it to the disk and close it, checking each step.
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) Fail(path, "cannot open for writing");
  const auto discard = [&](const std::string& what) {
    const int saved = errno;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    errno = saved;
    Fail(path, what);
  };
  for (std::size_t written = 0; written < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      errno = n == 0 ? EIO : saved;
      discard("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (!SyncAndClose(fd)) discard("write failed when syncing or closing");

  // Move it over the destination in one step, and make the rename durable.
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    discard("cannot rename the temporary file into place");
  }
  SyncFolder(path.parent_path());
}

std::string ReadFileBytes(const std::filesystem::path& path, const std::string& name) {
  const std::string named = name.empty() ? path.string() : name;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(
        named + (std::filesystem::exists(path, error) ? ": not a regular file" : ": no such file"));
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in.is_open() || in.bad()) throw InputError(named + ": cannot be read");
  return bytes.str();
}

int RemoveStrayTemporaries(const std::filesystem::path& dir) {
  int removed = 0;
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) return 0;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    // A file that went meanwhile (renamed into place) is no reason to stop.
    std::error_code stat_error;
    long pid = 0;
    if (!it->is_regular_file(stat_error) || !TemporaryPid(it->path().filename().string(), pid)) {
      continue;
    }
    // A writer that still runs keeps its file; one that is gone left it behind.
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    if (std::filesystem::remove(it->path(), ignored)) ++removed;
  }
  return removed;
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
  const int fd = ::open(partial_path().c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || !SyncAndClose(fd)) Fail(partial_path(), "cannot sync to the disk");
  if (::rename(partial_path().c_str(), path_.c_str()) != 0) {
    Fail(path_, "cannot rename the partial file into place");
  }
  SyncFolder(path_.parent_path());
}

}  // namespace vtrb
