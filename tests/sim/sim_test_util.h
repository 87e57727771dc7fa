#pragma once
// Helpers shared by the sim tests: small hand-written worlds.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scenes/world.h"
#include "sim/world.h"
#include "tests/fresh_dir.h"

namespace vtrb::sim::testing {

/// A fresh temporary directory for one test.
inline std::filesystem::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return vtrb::testing::FreshDir(std::string(info->test_suite_name()) + "." + info->name());
}

/// A flat grey plane with optional extra worldbody MJCF, and a straight 100 m route along +x.
inline scenes::GeneratedWorld FlatWorld(const std::filesystem::path& dir,
                                        const std::string& extra_body = "") {
  return scenes::GeneratedWorld{
      .name = "flat",
      .directory = dir,
      .assets_xml = R"(    <material name="grey" rgba="0.5 0.5 0.5 1"/>
    <material name="marker" rgba="1 0 0 1" emission="1"/>
)",
      .worldbody_xml =
          R"(    <geom name="ground" type="plane" size="200 200 1" material="grey" friction="0.5 0.005 0.0001"/>
)" + extra_body,
      .extent_m = 60.0,
      .route = scenes::Route({{0.0, 0.0}, {100.0, 0.0}})};
}

}  // namespace vtrb::sim::testing
