#include "scenarios/teach_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"

namespace vtrb::scenarios {

TeachLock::TeachLock(const std::filesystem::path& dir, const std::function<void()>& on_wait) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  if (errno == EWOULDBLOCK) on_wait();
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno != EINTR) {
      const std::string reason = std::strerror(errno);
      ::close(fd_);
      throw InputError(file.string() + ": cannot lock (" + reason + ")");
    }
  }
}

TeachLock::~TeachLock() { ::close(fd_); }

std::filesystem::path SavedTeachFile(const std::filesystem::path& dir) {
  return dir / "teach.json";
}

std::filesystem::path FailedTeachFile(const std::filesystem::path& dir) {
  return dir / "teach_failed.json";
}

void RecordFailedTeach(const std::filesystem::path& dir, const std::string& settings,
                       const std::string& error) {
  const nlohmann::json file = {
      {"format", "vtrbench failed teach"}, {"error", error}, {"settings", settings}};
  WriteFileAtomically(FailedTeachFile(dir), file.dump() + "\n");
}

void ThrowIfTeachFailed(const std::filesystem::path& dir, const std::string& settings) {
  const std::filesystem::path file = FailedTeachFile(dir);
  std::ifstream in(file, std::ios::binary);
  if (!in) return;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const nlohmann::json json = nlohmann::json::parse(bytes.str(), nullptr, false);
  if (!json.is_object() || json.value("format", "") != "vtrbench failed teach" ||
      !json.contains("settings") || !json["settings"].is_string()) {
    throw InputError(file.string() + ": not a vtrbench failed-teach record (damaged?)");
  }
  if (json["settings"].get<std::string>() != settings) {
    throw InputError(file.string() + ": records the failed teach of other settings; give this " +
                     "scenario another teach folder");
  }
  throw std::runtime_error(file.string() + ": this teach failed in an earlier run (" +
                           json.value("error", "") + "); delete the file to teach again");
}

}  // namespace vtrb::scenarios
