#include "sim/hdr_scene.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "robot/util/input_error.h"
#include "sim/renderer_kind.h"
#include "tests/fresh_dir.h"

namespace vtrb::sim {
namespace {

struct Model {
  std::unique_ptr<mjModel, decltype(&mj_deleteModel)> model{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, decltype(&mj_deleteData)> data{nullptr, mj_deleteData};
};

/// Compiles `body` (worldbody MJCF) with a 2 m-tile texture material "tiled".
Model Compile(const std::string& body) {
  const std::string xml = R"(<mujoco><asset>
    <texture name="tex_checker" type="2d" builtin="checker" width="64" height="64"/>
    <material name="tiled" texture="tex_checker" texrepeat="1 1" texuniform="true"/>
    <material name="plain" rgba="0.5 0.5 0.5 1"/>
  </asset><worldbody>)" + body +
                          "</worldbody></mujoco>";
  const std::filesystem::path file =
      vtrb::testing::FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name()) /
      "model.xml";
  std::ofstream(file) << xml;
  std::array<char, 1000> error{};
  Model m;
  m.model.reset(mj_loadXML(file.c_str(), nullptr, error.data(), error.size()));
  EXPECT_TRUE(m.model) << error.data();
  m.data.reset(mj_makeData(m.model.get()));
  mj_forward(m.model.get(), m.data.get());
  return m;
}

Eigen::Vector3f Position(const HdrVertex& v) {
  return {v.position[0], v.position[1], v.position[2]};
}
Eigen::Vector3f Normal(const HdrVertex& v) { return {v.normal[0], v.normal[1], v.normal[2]}; }

TEST(HdrScene, BoxFacesPointOutAndWindCounterClockwise) {
  const Model m =
      Compile(R"(<geom type="box" size="1 2 3" pos="10 0 3" euler="0 0 30" material="plain"/>)");
  const HdrScene scene = BuildHdrScene(m.model.get(), m.data.get(), {});
  ASSERT_EQ(scene.batches.size(), 1u);
  EXPECT_EQ(scene.indices.size(), 36u);  // 6 faces, 2 triangles each
  const Eigen::Vector3f centre(10, 0, 3);
  for (std::size_t i = 0; i < scene.indices.size(); i += 3) {
    const HdrVertex& a = scene.vertices[scene.indices[i]];
    const HdrVertex& b = scene.vertices[scene.indices[i + 1]];
    const HdrVertex& c = scene.vertices[scene.indices[i + 2]];
    const Eigen::Vector3f face = (Position(b) - Position(a)).cross(Position(c) - Position(a));
    // Counter-clockwise seen from outside: the winding's normal is the vertex normal, outward.
    EXPECT_GT(face.normalized().dot(Normal(a)), 0.999f);
    EXPECT_GT((Position(a) - centre).dot(Normal(a)), 0.0f);
  }
}

TEST(HdrScene, TextureCoordinatesSpanATileOverTwoOverTexrepeatMetres) {
  // MuJoCo maps a uniform 2D texture as s = 0.5 * texrepeat * x: one tile per 2 m here.
  const Model m = Compile(R"(<geom type="plane" size="10 10 1" material="tiled"/>)");
  const HdrScene scene = BuildHdrScene(m.model.get(), m.data.get(), {});
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.materials[0].tile_m, 2.0);
  EXPECT_EQ(scene.materials[0].texture_name, "tex_checker");
  for (const HdrVertex& v : scene.vertices) {
    EXPECT_NEAR(v.uv[0], v.position[0] / 2.0f, 1e-5f);   // u along x
    EXPECT_NEAR(v.uv[1], -v.position[1] / 2.0f, 1e-5f);  // v along -y (image rows run south)
    EXPECT_FLOAT_EQ(v.normal[2], 1.0f);
  }
}

TEST(HdrScene, SpheresLieOnTheirRadiusAndMovingGeomsStayInTheirFrame) {
  const Model m = Compile(R"(<geom type="sphere" size="0.5" pos="0 0 2" material="plain"/>
    <body pos="3 0 1"><freejoint/><geom type="sphere" size="0.25" material="plain"/></body>)");
  const HdrScene scene = BuildHdrScene(m.model.get(), m.data.get(), {.slices = 12, .stacks = 6});
  ASSERT_EQ(scene.batches.size(), 2u);
  for (const HdrBatch& batch : scene.batches) {
    const bool moving = batch.geom >= 0;
    const Eigen::Vector3f centre = moving ? Eigen::Vector3f::Zero() : Eigen::Vector3f(0, 0, 2);
    const float radius = moving ? 0.25f : 0.5f;
    for (std::uint32_t i = batch.first; i < batch.first + batch.count; ++i) {
      const HdrVertex& v = scene.vertices[scene.indices[i]];
      EXPECT_NEAR((Position(v) - centre).norm(), radius, 1e-5f);
      EXPECT_GT((Position(v) - centre).normalized().dot(Normal(v)), 0.999f);
    }
  }
}

TEST(HdrScene, InvisibleGroupsAndTransparentGeomsAreLeftOut) {
  const Model m = Compile(R"(<geom type="box" size="1 1 1" group="3" material="plain"/>
    <geom type="box" size="1 1 1" rgba="1 1 1 0"/>
    <geom type="box" size="1 1 1" pos="5 0 0" group="2" material="plain"/>)");
  const HdrScene scene = BuildHdrScene(m.model.get(), m.data.get(), {});
  EXPECT_EQ(scene.indices.size(), 36u);  // only the group-2 box
}

TEST(RendererKind, ParsesTheTwoNamesAndNamesTheFieldOtherwise) {
  EXPECT_EQ(ParseRendererKind("hdr", "camera.renderer"), RendererKind::kHdr);
  EXPECT_EQ(ParseRendererKind("mujoco", "camera.renderer"), RendererKind::kMujoco);
  EXPECT_EQ(RendererName(RendererKind::kHdr), "hdr");
  try {
    ParseRendererKind("opengl", "camera.renderer");
    FAIL() << "accepted an unknown renderer";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.renderer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vtrb::sim
