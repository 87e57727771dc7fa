#include "scenarios/teach_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"

namespace vtrb::scenarios {
namespace {

nlohmann::json PoseJson(const Pose3& T) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) out.push_back(T.matrix()(r, c));
  }
  return out;
}

Pose3 PoseFromJson(const nlohmann::json& values) {
  if (!values.is_array() || values.size() != 12) throw std::runtime_error("a pose is 12 numbers");
  Pose3 T = Pose3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = values.at(4 * r + c).get<double>();
  }
  return T;
}

/// The first line where two texts differ, as "'this' here, 'that' there".
std::string FirstDifference(const std::string& here, const std::string& there) {
  std::istringstream a(here);
  std::istringstream b(there);
  std::string line_a;
  std::string line_b;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) return "";
    if (!more_a) line_a.clear();
    if (!more_b) line_b.clear();
    if (line_a != line_b) return "'" + line_a + "' here, '" + line_b + "' there";
  }
}

}  // namespace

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
  if (!std::filesystem::exists(file)) return;
  const nlohmann::json json = nlohmann::json::parse(ReadFileBytes(file), nullptr, false);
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

void SaveTaught(const Taught& taught, const std::string& settings,
                const std::filesystem::path& dir) {
  localization::SavePoseGraph(taught.map, dir / "map.vtrbmap");
  nlohmann::json vertices = nlohmann::json::array();
  for (const Pose3& T : taught.T_world_vertex) vertices.push_back(PoseJson(T));
  nlohmann::json path = nlohmann::json::array();
  for (const Eigen::Vector2d& p : taught.path_gt) path.push_back({p.x(), p.y()});
  const nlohmann::json file = {
      {"format", "vtrbench teach"},    {"version", kTeachFileVersion},
      {"settings", settings},          {"distance_m", taught.distance_m},
      {"keyframes", taught.keyframes}, {"T_world_map", PoseJson(taught.T_world_map)},
      {"T_world_vertex", vertices},    {"path_gt", path}};
  WriteFileAtomically(SavedTeachFile(dir), file.dump() + "\n");
}

std::optional<Taught> LoadTaught(const std::string& settings, const std::filesystem::path& dir) {
  const std::filesystem::path file = SavedTeachFile(dir);
  if (!std::filesystem::exists(file)) return std::nullopt;

  // The header: format, version and the settings it was taught with.
  const nlohmann::json json = nlohmann::json::parse(ReadFileBytes(file), nullptr, false);
  if (json.is_discarded()) throw InputError(file.string() + ": not valid JSON (damaged?)");
  const auto text_of = [&](const char* key) {
    const auto it = json.find(key);
    return it != json.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  if (!json.is_object() || text_of("format") != "vtrbench teach") {
    throw InputError(file.string() + ": not a vtrbench teach file");
  }
  if (json.value("version", nlohmann::json()) != kTeachFileVersion) {
    throw InputError(file.string() + ": teach file version " +
                     json.value("version", nlohmann::json()).dump() +
                     ", this build reads version " + std::to_string(kTeachFileVersion) +
                     ": remove the folder to teach again");
  }
  const std::string saved_settings = text_of("settings");
  if (saved_settings != settings) {
    throw InputError(file.string() + ": holds the teach of other settings (" +
                     FirstDifference(settings, saved_settings) +
                     "); give this scenario another teach folder");
  }

  // The ground truth, then the map, which must have a vertex per ground-truth keyframe.
  Taught taught;
  try {
    taught.distance_m = json.at("distance_m").get<double>();
    // Checked before the conversion: a float outside int's range would make it undefined.
    const nlohmann::json& keyframes = json.at("keyframes");
    if (!keyframes.is_number_integer() || keyframes.get<double>() < 0 ||
        keyframes.get<double>() > std::numeric_limits<int>::max()) {
      throw std::runtime_error("keyframes is not a count");
    }
    taught.keyframes = keyframes.get<int>();
    taught.T_world_map = PoseFromJson(json.at("T_world_map"));
    for (const auto& T : json.at("T_world_vertex")) {
      taught.T_world_vertex.push_back(PoseFromJson(T));
    }
    for (const auto& p : json.at("path_gt")) {
      taught.path_gt.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    }
  } catch (const std::exception& e) {
    throw InputError(file.string() + ": malformed teach file (" + e.what() + ")");
  }
  taught.map = localization::LoadPoseGraph(dir / "map.vtrbmap");
  if (taught.path_gt.size() < 2 || taught.keyframes < 2 ||
      static_cast<std::size_t>(taught.keyframes) != taught.T_world_vertex.size() ||
      taught.map.RunSize(localization::PoseGraph::kTeachRun) != taught.T_world_vertex.size()) {
    throw InputError(file.string() + ": its keyframes do not match " +
                     (dir / "map.vtrbmap").string());
  }
  return taught;
}

}  // namespace vtrb::scenarios
