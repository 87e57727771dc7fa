#include "robot/stereo_rig.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/util/input_error.h"

namespace vtrb::robot {
namespace {

TEST(StereoRig, DefaultsAreTheXb3Calibration) {
  const StereoRig rig({});
  EXPECT_EQ(rig.width(), 512);
  EXPECT_EQ(rig.height(), 384);
  EXPECT_DOUBLE_EQ(rig.fu(), 388.4);
  EXPECT_DOUBLE_EQ(rig.baseline(), 0.24);
  EXPECT_DOUBLE_EQ(rig.cu(), 255.5);
  EXPECT_DOUBLE_EQ(rig.cv(), 191.5);
  // fovy that gives f = 388.4 px over 384 rows.
  EXPECT_NEAR(rig.VerticalFovDeg(), 2.0 * std::atan(192.0 / 388.4) * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(rig.VerticalFovDeg(), 52.61, 0.01);
}

TEST(StereoRig, MountIsAProperRotationPitchedDown) {
  const StereoRig rig({});
  const Eigen::Matrix3d R = rig.T_vehicle_left().linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // Optical axis: forward and 19.3 degrees down.
  const Eigen::Vector3d axis = R.col(2);
  EXPECT_NEAR(std::asin(-axis.z()) * 180.0 / M_PI, 19.3, 1e-9);
  EXPECT_GT(axis.x(), 0.9);
  // Right eye 0.24 m to the vehicle's right of the left eye.
  const Eigen::Vector3d offset =
      rig.T_vehicle_right().translation() - rig.T_vehicle_left().translation();
  EXPECT_NEAR((offset - Eigen::Vector3d(0, -0.24, 0)).norm(), 0.0, 1e-12);
}

TEST(StereoRig, ProjectionAndTriangulationAreInverse) {
  const StereoRig rig({});
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, -0.2, 4.0), Eigen::Vector3d(-2.0, 1.0, 15.0),
        Eigen::Vector3d(0.0, 0.0, 1.0)}) {
    const auto pixel = rig.ProjectLeftCamera(p);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR(pixel->disparity, rig.fu() * rig.baseline() / p.z(), 1e-12);
    EXPECT_NEAR((rig.Triangulate(*pixel) - p).norm(), 0.0, 1e-9);
  }
  // The optical axis lands on the principal point; points behind the camera do not project.
  const auto centre = rig.ProjectLeftCamera({0, 0, 5});
  EXPECT_DOUBLE_EQ(centre->u, rig.cu());
  EXPECT_DOUBLE_EQ(centre->v, rig.cv());
  EXPECT_FALSE(rig.ProjectLeftCamera({0, 0, -1}).has_value());
}

TEST(StereoRig, PointAheadOnTheGroundIsBelowTheImageCentre) {
  const StereoRig rig({});
  // 4 m ahead on the ground (vehicle origin is at axle height, 0.3175 m above ground): 25.7 deg
  // below the horizon, more than the 19.3 deg pitch, so below the image centre.
  const auto pixel = rig.ProjectVehicle({4.0, 0.12, -0.3175});
  ASSERT_TRUE(pixel.has_value());
  EXPECT_NEAR(pixel->u, rig.cu(), 1e-9);
  EXPECT_GT(pixel->v, rig.cv());
  EXPECT_LT(pixel->v, rig.height());
}

TEST(StereoRig, RejectsBadCalibration) {
  StereoRig::Config config;
  config.baseline_m = 0.0;
  EXPECT_THROW(StereoRig{config}, InputError);
  config = {};
  config.width = 4;
  EXPECT_THROW(StereoRig{config}, InputError);
  config = {};
  config.pitch_down_deg = 95;
  EXPECT_THROW(StereoRig{config}, InputError);
}

}  // namespace
}  // namespace vtrb::robot
