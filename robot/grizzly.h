#pragma once

#include <array>
#include <string>

#include "robot/stereo_rig.h"
#include "robot/twist.h"

namespace vtrb::robot {

/// One headlight spotlight, mounted on the chassis. Positions in the vehicle frame, metres.
struct HeadlightConfig {
  double cutoff_deg = 38.0;  ///< half-angle of the cone
  double exponent = 4.0;     ///< fall-off towards the cone's edge (OpenGL spot exponent, 0..128)
  /// Constant, linear, quadratic (1/m^2): with the grazing angle this lights the ground well to
  /// about 10 m and fades out by about 20 m.
  std::array<double, 3> attenuation{1.0, 0.0, 0.004};
  /// Colour; above 1 so that the near ground saturates like a real headlight pool (OpenGL clamps
  /// only the lit result).
  std::array<double, 3> diffuse{2.2, 2.2, 2.0};
  double height_m = 0.35;      ///< above the vehicle origin
  double forward_m = 0.90;     ///< ahead of the vehicle origin
  double spacing_m = 0.60;     ///< between the two lights
  double tilt_down_deg = 4.0;  ///< beam below the horizon
};

/// Physical parameters of the Clearpath Grizzly (from its public URDF). The vehicle frame is the
/// chassis frame: origin on the centre line, midway between the axles, at wheel-axle height; x
/// forward, z up.
struct GrizzlyParams {
  double chassis_length_m = 1.75;
  double chassis_width_m = 0.71;
  double chassis_height_m = 0.50;
  double chassis_centre_height_m = 0.13;  ///< chassis box centre above the vehicle origin
  double chassis_mass_kg = 487.0;
  double front_axle_mass_kg = 113.0;
  double front_axle_roll_limit_rad = 0.2;  ///< passive roll joint range, +-
  double wheel_mass_kg = 15.0;
  double wheelbase_m = 0.896;
  double track_m = 1.074;
  double wheel_radius_m = 0.3175;
  double wheel_width_m = 0.267;
  double wheel_friction =
      0.5;  ///< sliding friction of tyre on ground (MuJoCo takes the larger of tyre and ground)
  double wheel_motor_gain = 3000.0;  ///< velocity actuator gain, N m s / rad
  double wheel_torque_limit_nm = 1500.0;
  double max_wheel_speed_radps = 15.75;  ///< 5 m/s top speed at the tyre
  /// Effective track multiplier of the skid-steer model: omega = (v_right - v_left) / (k * track).
  /// Calibrated against the simulation (tests/robot: SkidSteerCalibration, and the README).
  double effective_track_factor = 3.35;
  HeadlightConfig headlight;

  /// Throws vtrb::InputError naming the field when a value is out of range.
  void Validate() const;
};

/// Angular speeds of the four wheels, radians per second, positive rolls the vehicle forward.
struct WheelSpeeds {
  double front_left = 0.0;
  double front_right = 0.0;
  double rear_left = 0.0;
  double rear_right = 0.0;
};

/// Skid-steer inverse kinematics: the wheel speeds that give `twist`, saturated at the wheel speed
/// limit while keeping the ratio of the two sides (so the path's curvature is kept).
WheelSpeeds SkidSteerWheelSpeeds(const TwistCommand& twist, const GrizzlyParams& params);

/// Skid-steer forward kinematics: the twist the wheel speeds give on level ground without slip.
TwistCommand SkidSteerTwist(const WheelSpeeds& wheels, const GrizzlyParams& params);

/// Names of the Grizzly's elements in the generated MJCF.
struct GrizzlyNames {
  static constexpr const char* kRootBody = "grizzly";
  static constexpr const char* kRootJoint = "grizzly_root";
  static constexpr const char* kLeftCamera = "grizzly_left_eye";
  static constexpr const char* kRightCamera = "grizzly_right_eye";
  static constexpr const char* kHeadlightLeft = "grizzly_headlight_left";
  static constexpr const char* kHeadlightRight = "grizzly_headlight_right";
  static constexpr std::array<const char*, 4> kWheelActuators{
      "grizzly_motor_fl", "grizzly_motor_fr", "grizzly_motor_rl", "grizzly_motor_rr"};
};

/// MJCF fragments of the Grizzly, to be placed inside a world's <asset>, <worldbody> and
/// <actuator>.
struct GrizzlyMjcf {
  std::string assets;
  std::string body;
  std::string actuators;
};

/// Generates the Grizzly's MJCF from its parameters and the stereo rig: chassis on a free joint,
/// front axle on a passive roll joint, four wheels on hinges with velocity actuators, both stereo
/// eyes and two headlights (the renderer drops them from the scene while they are off).
GrizzlyMjcf MakeGrizzlyMjcf(const GrizzlyParams& params, const StereoRig& rig);

}  // namespace vtrb::robot
