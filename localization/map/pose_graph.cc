#include "localization/map/pose_graph.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>

#include "robot/util/atomic_file.h"
#include "robot/util/check.h"
#include "robot/util/fnv1a.h"
#include "robot/util/input_error.h"

namespace vtrb::localization {
namespace {

static_assert(std::endian::native == std::endian::little, "map files are little-endian");

constexpr char kMagic[8] = {'V', 'T', 'R', 'B', 'M', 'A', 'P', '\0'};
constexpr std::size_t kHeaderBytes = sizeof(kMagic) + 4 + 8;

/// Appends plain values to a byte string.
class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void PutBytes(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  void PutString(const std::string& text) {
    Put<std::uint32_t>(static_cast<std::uint32_t>(text.size()));
    PutBytes(text.data(), text.size());
  }
  void PutPose(const Pose3& T) {
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) Put<double>(T.matrix()(row, col));
    }
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads plain values from a byte string; running past the end is a truncated file.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  template <typename T>
  T Get() {
    T value;
    GetBytes(&value, sizeof(T));
    return value;
  }
  void GetBytes(void* out, std::size_t size) {
    if (size > bytes_.size() - offset_) Fail("truncated payload");
    std::memcpy(out, bytes_.data() + offset_, size);
    offset_ += size;
  }
  /// A count of items of `item_bytes` each that must fit in what is left.
  std::uint64_t GetCount(std::size_t item_bytes) {
    const std::uint64_t count = Get<std::uint64_t>();
    if (item_bytes > 0 && count > (bytes_.size() - offset_) / item_bytes) Fail("truncated payload");
    return count;
  }
  std::string GetString() {
    const std::uint32_t size = Get<std::uint32_t>();
    if (size > bytes_.size() - offset_) Fail("truncated payload");
    std::string text(bytes_.substr(offset_, size));
    offset_ += size;
    return text;
  }
  Pose3 GetPose() {
    Pose3 T = Pose3::Identity();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) T.matrix()(row, col) = Get<double>();
    }
    return T;
  }
  bool AtEnd() const { return offset_ == bytes_.size(); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError("map file '" + file_ + "': " + what);
  }

 private:
  std::string_view bytes_;
  std::size_t offset_ = 0;
  std::string file_;
};

bool SameFeatures(const StereoFeatures& a, const StereoFeatures& b) {
  const cv::Mat& da = a.features.descriptors;
  const cv::Mat& db = b.features.descriptors;
  const bool same_descriptors =
      da.rows == db.rows && da.cols == db.cols && da.type() == db.type() &&
      (da.empty() || std::memcmp(da.data, db.data, da.total() * da.elemSize()) == 0);
  return a.features.kind == b.features.kind && a.features.keypoints == b.features.keypoints &&
         a.features.scores == b.features.scores && same_descriptors &&
         a.landmarks_vehicle == b.landmarks_vehicle;
}

void WriteVertex(Writer& out, const Vertex& vertex) {
  const Features& features = vertex.features.features;
  VTRB_CHECK(features.scores.size() == features.size());
  VTRB_CHECK(vertex.features.landmarks_vehicle.size() == features.size());
  out.Put(vertex.id.run);
  out.Put(vertex.id.index);
  out.Put(vertex.t_ns);
  out.PutString(features.kind);
  out.Put<std::uint64_t>(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    out.Put(features.keypoints[i].x());
    out.Put(features.keypoints[i].y());
    out.Put(features.scores[i]);
    for (int axis = 0; axis < 3; ++axis) out.Put(vertex.features.landmarks_vehicle[i](axis));
  }
  // Descriptors: type, rows, columns, then the rows' bytes.
  const cv::Mat descriptors =
      features.descriptors.isContinuous() ? features.descriptors : features.descriptors.clone();
  out.Put<std::int32_t>(descriptors.empty() ? -1 : descriptors.type());
  out.Put<std::uint32_t>(static_cast<std::uint32_t>(descriptors.rows));
  out.Put<std::uint32_t>(static_cast<std::uint32_t>(descriptors.cols));
  if (!descriptors.empty())
    out.PutBytes(descriptors.data, descriptors.total() * descriptors.elemSize());
}

Vertex ReadVertex(Reader& in) {
  Vertex vertex;
  vertex.id.run = in.Get<std::uint32_t>();
  vertex.id.index = in.Get<std::uint32_t>();
  vertex.t_ns = in.Get<std::int64_t>();
  Features& features = vertex.features.features;
  features.kind = in.GetString();
  const std::uint64_t count = in.GetCount(2 * sizeof(float) + sizeof(float) + 3 * sizeof(double));
  for (std::uint64_t i = 0; i < count; ++i) {
    const float u = in.Get<float>();
    const float v = in.Get<float>();
    features.keypoints.emplace_back(u, v);
    features.scores.push_back(in.Get<float>());
    Eigen::Vector3d landmark;
    for (int axis = 0; axis < 3; ++axis) landmark(axis) = in.Get<double>();
    vertex.features.landmarks_vehicle.push_back(landmark);
  }
  const std::int32_t type = in.Get<std::int32_t>();
  const std::uint32_t rows = in.Get<std::uint32_t>();
  const std::uint32_t cols = in.Get<std::uint32_t>();
  if (type == -1) {
    if (rows != 0 || cols != 0) in.Fail("bad descriptor block");
  } else {
    if (type != CV_32F && type != CV_8U) in.Fail("bad descriptor type " + std::to_string(type));
    if (rows != count || cols == 0 || cols > 4096) in.Fail("bad descriptor size");
    features.descriptors.create(static_cast<int>(rows), static_cast<int>(cols), type);
    in.GetBytes(features.descriptors.data,
                features.descriptors.total() * features.descriptors.elemSize());
  }
  return vertex;
}

}  // namespace

VertexId PoseGraph::AddKeyframe(std::uint32_t run, std::int64_t t_ns, StereoFeatures features,
                                const Pose3& T_previous_new) {
  const VertexId id{run, RunSize(run)};
  AddVertex({.id = id, .t_ns = t_ns, .features = std::move(features)});
  if (id.index > 0) {
    AddEdge({.from = {run, id.index - 1},
             .to = id,
             .kind = EdgeKind::kTemporal,
             .T_from_to = T_previous_new});
  }
  return id;
}

void PoseGraph::AddSpatialEdge(VertexId from, VertexId to, const Pose3& T_from_to) {
  AddEdge({.from = from, .to = to, .kind = EdgeKind::kSpatial, .T_from_to = T_from_to});
}

void PoseGraph::AddVertex(Vertex vertex) {
  const VertexId id = vertex.id;
  vertex.features.DropDenseLookups();
  if (!vertices_.emplace(id, std::move(vertex)).second) {
    throw InputError("pose graph: duplicate vertex (" + std::to_string(id.run) + ", " +
                     std::to_string(id.index) + ")");
  }
}

void PoseGraph::AddEdge(const Edge& edge) {
  if (!Contains(edge.from) || !Contains(edge.to)) {
    throw InputError("pose graph: edge between vertices that do not exist");
  }
  edges_.push_back(edge);
}

const Vertex& PoseGraph::vertex(VertexId id) const {
  const auto found = vertices_.find(id);
  VTRB_CHECK(found != vertices_.end());
  return found->second;
}

std::uint32_t PoseGraph::RunSize(std::uint32_t run) const {
  // Vertices are ordered by (run, index): count the run's range.
  const auto first = vertices_.lower_bound({run, 0});
  const auto last = vertices_.lower_bound({run + 1, 0});
  return static_cast<std::uint32_t>(std::distance(first, last));
}

std::vector<Pose3> PoseGraph::RunPoses(std::uint32_t run) const {
  // The temporal edge into each vertex of the run.
  const std::uint32_t size = RunSize(run);
  std::vector<const Edge*> into(size, nullptr);
  for (const Edge& edge : edges_) {
    if (edge.kind == EdgeKind::kTemporal && edge.to.run == run && edge.from.run == run &&
        edge.from.index + 1 == edge.to.index && edge.to.index < size) {
      into[edge.to.index] = &edge;
    }
  }
  // Compose along the run.
  std::vector<Pose3> poses(size, Pose3::Identity());
  for (std::uint32_t index = 1; index < size; ++index) {
    VTRB_CHECK(into[index] != nullptr);
    poses[index] = poses[index - 1] * into[index]->T_from_to;
  }
  return poses;
}

bool PoseGraph::operator==(const PoseGraph& other) const {
  if (vertices_.size() != other.vertices_.size() || edges_.size() != other.edges_.size()) {
    return false;
  }
  for (auto a = vertices_.begin(), b = other.vertices_.begin(); a != vertices_.end(); ++a, ++b) {
    if (a->first != b->first || a->second.t_ns != b->second.t_ns ||
        !SameFeatures(a->second.features, b->second.features)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const Edge& a = edges_[i];
    const Edge& b = other.edges_[i];
    if (a.from != b.from || a.to != b.to || a.kind != b.kind ||
        a.T_from_to.matrix() != b.T_from_to.matrix()) {
      return false;
    }
  }
  return true;
}

void SavePoseGraph(const PoseGraph& graph, const std::filesystem::path& file) {
  // Payload: vertices, then edges.
  Writer payload;
  payload.Put<std::uint64_t>(graph.vertices().size());
  for (const auto& [id, vertex] : graph.vertices()) WriteVertex(payload, vertex);
  payload.Put<std::uint64_t>(graph.edges().size());
  for (const Edge& edge : graph.edges()) {
    payload.Put(edge.from.run);
    payload.Put(edge.from.index);
    payload.Put(edge.to.run);
    payload.Put(edge.to.index);
    payload.Put(static_cast<std::uint8_t>(edge.kind));
    payload.PutPose(edge.T_from_to);
  }

  // Header, payload, checksum.
  Writer out;
  out.PutBytes(kMagic, sizeof(kMagic));
  out.Put(kPoseGraphFormatVersion);
  out.Put<std::uint64_t>(payload.bytes().size());
  out.bytes() += payload.bytes();
  out.Put(Fnv1a64(payload.bytes()));
  WriteFileAtomically(file, out.bytes());
}

PoseGraph LoadPoseGraph(const std::filesystem::path& file) {
  // Read the whole file.
  std::ifstream in(file, std::ios::binary);
  const std::string name = file.string();
  if (!in) throw InputError("map file '" + name + "': cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  // Header: magic, version, payload size; then the checksum over the payload.
  Reader header(bytes, name);
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    header.Fail("not a vtrbench map (bad magic)");
  }
  if (bytes.size() < kHeaderBytes) header.Fail("truncated header");
  char magic[sizeof(kMagic)];
  header.GetBytes(magic, sizeof(magic));
  const auto version = header.Get<std::uint32_t>();
  if (version != kPoseGraphFormatVersion) {
    header.Fail("unsupported format version " + std::to_string(version) + " (this build reads " +
                std::to_string(kPoseGraphFormatVersion) + ")");
  }
  // The payload and its 8-byte checksum fill the rest exactly. Compared without adding to the
  // size read from the file, which may be anything up to 2^64 - 1.
  const auto payload_size = header.Get<std::uint64_t>();
  const std::size_t rest = bytes.size() - kHeaderBytes;
  if (rest < 8 || payload_size != rest - 8) {
    header.Fail(rest < 8 || payload_size > rest - 8 ? "truncated (the header gives a payload of " +
                                                          std::to_string(payload_size) + " bytes)"
                                                    : "trailing bytes after the map");
  }
  const std::string_view payload(bytes.data() + kHeaderBytes, payload_size);
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + kHeaderBytes + payload_size, 8);
  if (checksum != Fnv1a64(payload)) header.Fail("checksum mismatch (the file is altered)");

  // Payload: vertices, then edges.
  Reader reader(payload, name);
  PoseGraph graph;
  try {
    const std::uint64_t vertex_count = reader.GetCount(16);
    for (std::uint64_t i = 0; i < vertex_count; ++i) graph.AddVertex(ReadVertex(reader));
    const std::uint64_t edge_count = reader.GetCount(17 + 12 * sizeof(double));
    for (std::uint64_t i = 0; i < edge_count; ++i) {
      Edge edge;
      edge.from.run = reader.Get<std::uint32_t>();
      edge.from.index = reader.Get<std::uint32_t>();
      edge.to.run = reader.Get<std::uint32_t>();
      edge.to.index = reader.Get<std::uint32_t>();
      const auto kind = reader.Get<std::uint8_t>();
      if (kind > 1) reader.Fail("bad edge kind " + std::to_string(kind));
      edge.kind = static_cast<EdgeKind>(kind);
      edge.T_from_to = reader.GetPose();
      graph.AddEdge(edge);
    }
  } catch (const InputError& error) {
    const std::string what = error.what();
    if (what.rfind("map file", 0) == 0) throw;
    reader.Fail(what);
  }
  if (!reader.AtEnd()) reader.Fail("trailing bytes in the payload");
  return graph;
}

}  // namespace vtrb::localization
