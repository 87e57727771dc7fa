#pragma once

#include <compare>
#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "localization/features/features.h"
#include "robot/pose.h"

namespace vtrb::localization {

/// Vertex id as in VT&R: the run that made it and its index within that run.
struct VertexId {
  std::uint32_t run = 0;
  std::uint32_t index = 0;
  auto operator<=>(const VertexId&) const = default;
};

/// A keyframe of a run: its capture time and its stereo features (landmarks in its vehicle frame).
struct Vertex {
  VertexId id;
  std::int64_t t_ns = 0;
  StereoFeatures features;
};

/// Temporal edges come from VO between consecutive vertices of a run; spatial edges from
/// localizing a repeat vertex against a taught one.
enum class EdgeKind : std::uint8_t { kTemporal = 0, kSpatial = 1 };

/// A relative pose between two vertices: T_from_to = pose of `to`'s vehicle frame in `from`'s.
struct Edge {
  VertexId from;
  VertexId to;
  EdgeKind kind = EdgeKind::kTemporal;
  Pose3 T_from_to = Pose3::Identity();
};

/// The VT&R map: vertices of the teach run and of repeats, linked by temporal and spatial edges.
/// The teach run (run 0) is privileged: its vertices and temporal edges are the path to repeat.
class PoseGraph {
 public:
  static constexpr std::uint32_t kTeachRun = 0;

  /// Appends a vertex to `run` (its index is the run's next) and, unless it is the run's first, a
  /// temporal edge from the run's previous vertex with T_previous_new. Returns the new id. Like
  /// AddVertex, keeps the features without their per-pixel lookups (DropDenseLookups).
  VertexId AddKeyframe(std::uint32_t run, std::int64_t t_ns, StereoFeatures features,
                       const Pose3& T_previous_new);
  /// Adds a spatial edge (a localization of `to` against `from`). Both must exist.
  void AddSpatialEdge(VertexId from, VertexId to, const Pose3& T_from_to);
  /// Adds a vertex or an edge as they are (loading). Throws vtrb::InputError on a duplicate vertex
  /// or an edge whose ends do not exist.
  void AddVertex(Vertex vertex);
  void AddEdge(const Edge& edge);

  bool Contains(VertexId id) const { return vertices_.count(id) > 0; }
  /// The vertex `id`; it must exist.
  const Vertex& vertex(VertexId id) const;
  const std::map<VertexId, Vertex>& vertices() const { return vertices_; }
  const std::vector<Edge>& edges() const { return edges_; }
  /// Number of vertices in `run`.
  std::uint32_t RunSize(std::uint32_t run) const;
  /// A temporal edge between vertices of the teach run.
  static bool IsPrivileged(const Edge& edge) {
    return edge.kind == EdgeKind::kTemporal && edge.from.run == kTeachRun &&
           edge.to.run == kTeachRun;
  }
  /// Poses of the run's vertices in its first vertex's frame, T_first_vertex, composed along the
  /// run's temporal edges (index order). The run must be contiguous from index 0.
  std::vector<Pose3> RunPoses(std::uint32_t run) const;

  bool operator==(const PoseGraph& other) const;

 private:
  std::map<VertexId, Vertex> vertices_;
  std::vector<Edge> edges_;
};

/// Map file format version written by SavePoseGraph.
inline constexpr std::uint32_t kPoseGraphFormatVersion = 1;

/// Writes the map atomically (temporary file and rename): magic "VTRBMAP\0", version (u32),
/// payload size (u64), payload, FNV-1a 64 checksum of the payload (u64); little-endian.
void SavePoseGraph(const PoseGraph& graph, const std::filesystem::path& file);

/// Reads a map written by SavePoseGraph. Throws vtrb::InputError naming the file when it is
/// missing, truncated, altered (checksum), of another format or version, or inconsistent.
PoseGraph LoadPoseGraph(const std::filesystem::path& file);

}  // namespace vtrb::localization
