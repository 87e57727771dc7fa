#include "localization/map/pose_graph.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>

#include "robot/util/check.h"
#include "robot/util/input_error.h"
#include "tests/fresh_dir.h"

namespace vtrb::localization {
namespace {

/// A fresh temporary directory for one test.
std::filesystem::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return vtrb::testing::FreshDir(std::string(info->test_suite_name()) + "." + info->name());
}

StereoFeatures RandomFeatures(int count, int type, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> uniform(0.0f, 500.0f);
  StereoFeatures features;
  features.features.kind = type == CV_32F ? "sift" : "orb";
  for (int i = 0; i < count; ++i) {
    features.features.keypoints.emplace_back(uniform(rng), uniform(rng));
    features.features.scores.push_back(uniform(rng));
    features.landmarks_vehicle.emplace_back(uniform(rng), -uniform(rng), 0.01 * uniform(rng));
  }
  features.features.descriptors.create(count, type == CV_32F ? 128 : 32, type);
  cv::randu(features.features.descriptors, 0, 255);
  return features;
}

/// A teach run of 4 vertices and a repeat of 2, with a spatial edge.
PoseGraph SomeGraph() {
  std::mt19937_64 rng(8);
  PoseGraph graph;
  for (int i = 0; i < 4; ++i) {
    graph.AddKeyframe(PoseGraph::kTeachRun, 100'000'000LL * i, RandomFeatures(50 + i, CV_32F, rng),
                      PlanarPose(0.3, 0.01 * i, 0.02));
  }
  for (int i = 0; i < 2; ++i) {
    graph.AddKeyframe(1, 5'000'000'000LL + i, RandomFeatures(20, CV_8U, rng),
                      PlanarPose(0.31, 0.0, -0.01));
  }
  graph.AddSpatialEdge({0, 1}, {1, 0}, PlanarPose(0.05, 0.5, 0.01));
  return graph;
}

std::string ReadAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void WriteAll(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

/// The message of the InputError that loading `file` throws ("" if none).
std::string LoadError(const std::filesystem::path& file) {
  try {
    LoadPoseGraph(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseGraph, BuildsRunsWithTemporalEdgesAndPrivilegedTeach) {
  const PoseGraph graph = SomeGraph();
  EXPECT_EQ(graph.RunSize(0), 4u);
  EXPECT_EQ(graph.RunSize(1), 2u);
  ASSERT_EQ(graph.edges().size(), 3u + 1u + 1u);
  EXPECT_TRUE(PoseGraph::IsPrivileged(graph.edges()[0]));
  EXPECT_FALSE(PoseGraph::IsPrivileged(graph.edges().back()));
  const std::vector<Pose3> poses = graph.RunPoses(0);
  ASSERT_EQ(poses.size(), 4u);
  const Pose3 expected =
      PlanarPose(0.3, 0.01, 0.02) * PlanarPose(0.3, 0.02, 0.02) * PlanarPose(0.3, 0.03, 0.02);
  EXPECT_TRUE(poses[3].matrix().isApprox(expected.matrix(), 1e-12));
  EXPECT_THROW(graph.vertex({7, 0}), InvariantError);
}

TEST(PoseGraph, SaveThenLoadGivesTheSameGraph) {
  const std::filesystem::path file = TestDir() / "map.vtrbmap";
  const PoseGraph graph = SomeGraph();
  SavePoseGraph(graph, file);
  const PoseGraph loaded = LoadPoseGraph(file);
  EXPECT_TRUE(loaded == graph);
  EXPECT_EQ(loaded.vertex({1, 1}).features.features.descriptors.type(), CV_8U);
  EXPECT_FALSE(loaded == PoseGraph());
}

TEST(PoseGraph, TruncatedAlteredAndForeignFilesAreErrorsNamingTheFile) {
  const std::filesystem::path dir = TestDir();
  const std::filesystem::path good = dir / "good.vtrbmap";
  SavePoseGraph(SomeGraph(), good);
  const std::string bytes = ReadAll(good);

  // Truncated at several places, header included.
  for (const std::size_t keep :
       {std::size_t{3}, std::size_t{15}, bytes.size() / 2, bytes.size() - 1}) {
    const std::filesystem::path file = dir / ("truncated_" + std::to_string(keep) + ".vtrbmap");
    WriteAll(file, bytes.substr(0, keep));
    const std::string message = LoadError(file);
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  }

  // One byte altered in the payload.
  std::string altered = bytes;
  altered[bytes.size() / 2] ^= 0x10;
  WriteAll(dir / "altered.vtrbmap", altered);
  const std::string altered_message = LoadError(dir / "altered.vtrbmap");
  EXPECT_NE(altered_message.find((dir / "altered.vtrbmap").string()), std::string::npos);
  EXPECT_NE(altered_message.find("checksum"), std::string::npos) << altered_message;

  // Another format, another version, a missing file.
  WriteAll(dir / "foreign.png", "\x89PNG\r\n\x1a\n and then some bytes of an image");
  EXPECT_NE(LoadError(dir / "foreign.png").find("magic"), std::string::npos);
  std::string future = bytes;
  future[8] = 9;
  WriteAll(dir / "future.vtrbmap", future);
  EXPECT_NE(LoadError(dir / "future.vtrbmap").find("version 9"), std::string::npos);
  EXPECT_NE(LoadError(dir / "missing.vtrbmap").find("missing.vtrbmap"), std::string::npos);
}

TEST(PoseGraph, APayloadSizeThatWrapsAroundIsTruncationNotARead) {
  // A valid header whose payload size is 2^64 - 8 + k (k < 8): size + 8 wraps to k, which a
  // length check that adds 8 would take for the k bytes that follow.
  const std::filesystem::path dir = TestDir();
  const std::filesystem::path good = dir / "good.vtrbmap";
  SavePoseGraph(SomeGraph(), good);
  const std::string header = ReadAll(good).substr(0, 12);  // magic and version
  for (const std::uint64_t k : {std::uint64_t{0}, std::uint64_t{4}, std::uint64_t{7}}) {
    std::string crafted = header;
    const std::uint64_t size = ~std::uint64_t{0} - 7 + k;  // 2^64 - 8 + k
    crafted.append(reinterpret_cast<const char*>(&size), sizeof(size));
    crafted.append(k, '\0');
    const std::filesystem::path file = dir / ("wrap_" + std::to_string(k) + ".vtrbmap");
    WriteAll(file, crafted);
    const std::string message = LoadError(file);
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace vtrb::localization
