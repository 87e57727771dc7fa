#include "robot/grizzly.h"

#include <gtest/gtest.h>

#include "robot/util/input_error.h"

namespace vtrb::robot {
namespace {

TEST(SkidSteer, InverseThenForwardGivesTheTwist) {
  const GrizzlyParams params;
  for (const TwistCommand twist : {TwistCommand{0.8, 0.3}, TwistCommand{-0.5, 0.0},
                                   TwistCommand{0.0, 1.0}, TwistCommand{1.2, -0.7}}) {
    const TwistCommand back = SkidSteerTwist(SkidSteerWheelSpeeds(twist, params), params);
    EXPECT_NEAR(back.linear_mps, twist.linear_mps, 1e-12);
    EXPECT_NEAR(back.angular_radps, twist.angular_radps, 1e-12);
  }
}

TEST(SkidSteer, StraightDriveTurnsAllWheelsAlike) {
  const GrizzlyParams params;
  const WheelSpeeds w = SkidSteerWheelSpeeds({1.0, 0.0}, params);
  EXPECT_NEAR(w.front_left, 1.0 / params.wheel_radius_m, 1e-12);
  EXPECT_DOUBLE_EQ(w.front_left, w.front_right);
  EXPECT_DOUBLE_EQ(w.rear_left, w.rear_right);
}

TEST(SkidSteer, SaturationKeepsTheCurvature) {
  const GrizzlyParams params;
  const TwistCommand fast{10.0, 4.0};
  const WheelSpeeds w = SkidSteerWheelSpeeds(fast, params);
  EXPECT_LE(std::max(std::abs(w.front_left), std::abs(w.front_right)),
            params.max_wheel_speed_radps + 1e-12);
  const TwistCommand got = SkidSteerTwist(w, params);
  EXPECT_NEAR(got.angular_radps / got.linear_mps, fast.angular_radps / fast.linear_mps, 1e-12);
}

TEST(GrizzlyMjcf, HasBodiesCamerasLightsAndMotors) {
  const GrizzlyParams params;
  const StereoRig rig({});
  const GrizzlyMjcf mjcf = MakeGrizzlyMjcf(params, rig);
  for (const char* name :
       {GrizzlyNames::kRootJoint, GrizzlyNames::kLeftCamera, GrizzlyNames::kRightCamera,
        GrizzlyNames::kHeadlightLeft, GrizzlyNames::kHeadlightRight, "grizzly_axle_roll"}) {
    EXPECT_NE(mjcf.body.find(std::string("\"") + name + "\""), std::string::npos) << name;
  }
  for (const char* name : GrizzlyNames::kWheelActuators) {
    EXPECT_NE(mjcf.actuators.find(name), std::string::npos) << name;
  }
  EXPECT_NE(mjcf.body.find("mass=\"487\""), std::string::npos);
  EXPECT_NE(mjcf.body.find("mass=\"113\""), std::string::npos);
}

TEST(GrizzlyParams, ValidateNamesTheField) {
  GrizzlyParams params;
  params.wheel_radius_m = -1;
  try {
    params.Validate();
    FAIL() << "accepted a negative wheel radius";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wheel_radius_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vtrb::robot
