#include "robot/grizzly.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "robot/util/input_error.h"
#include "robot/util/mjcf_text.h"

namespace vtrb::robot {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

void Require(bool ok, const char* field, const char* allowed) {
  if (!ok) throw InputError(std::string("grizzly: field '") + field + "' must be " + allowed);
}

}  // namespace

void GrizzlyParams::Validate() const {
  Require(chassis_length_m > 0.1 && chassis_length_m < 10, "chassis_length_m", "in (0.1, 10) m");
  Require(chassis_width_m > 0.1 && chassis_width_m < 10, "chassis_width_m", "in (0.1, 10) m");
  Require(chassis_height_m > 0.05 && chassis_height_m < 5, "chassis_height_m", "in (0.05, 5) m");
  Require(chassis_mass_kg > 0, "chassis_mass_kg", "> 0 kg");
  Require(front_axle_mass_kg > 0, "front_axle_mass_kg", "> 0 kg");
  Require(front_axle_roll_limit_rad >= 0 && front_axle_roll_limit_rad < 1.5,
          "front_axle_roll_limit_rad", "in [0, 1.5) rad");
  Require(wheel_mass_kg > 0, "wheel_mass_kg", "> 0 kg");
  Require(wheelbase_m > 0 && wheelbase_m < chassis_length_m, "wheelbase_m",
          "in (0, chassis_length_m)");
  Require(track_m > 0 && track_m < 5, "track_m", "in (0, 5) m");
  Require(wheel_radius_m > 0.02 && wheel_radius_m < 2, "wheel_radius_m", "in (0.02, 2) m");
  Require(wheel_width_m > 0.01 && wheel_width_m < track_m, "wheel_width_m", "in (0.01, track_m)");
  Require(wheel_friction > 0 && wheel_friction <= 3, "wheel_friction", "in (0, 3]");
  Require(wheel_motor_gain > 0, "wheel_motor_gain", "> 0");
  Require(wheel_torque_limit_nm > 0, "wheel_torque_limit_nm", "> 0 N m");
  Require(max_wheel_speed_radps > 0, "max_wheel_speed_radps", "> 0 rad/s");
  Require(effective_track_factor >= 1.0 && effective_track_factor <= 5.0, "effective_track_factor",
          "in [1, 5]");
  Require(headlight.cutoff_deg > 0 && headlight.cutoff_deg <= 90, "headlight.cutoff_deg",
          "in (0, 90] deg");
  Require(headlight.exponent >= 0 && headlight.exponent <= 128, "headlight.exponent",
          "in [0, 128]");
  Require(headlight.attenuation[0] >= 0 && headlight.attenuation[1] >= 0 &&
              headlight.attenuation[2] >= 0 &&
              headlight.attenuation[0] + headlight.attenuation[1] + headlight.attenuation[2] > 0,
          "headlight.attenuation", ">= 0 each, not all 0");
  Require(headlight.diffuse[0] >= 0 && headlight.diffuse[1] >= 0 && headlight.diffuse[2] >= 0 &&
              headlight.diffuse[0] <= 10 && headlight.diffuse[1] <= 10 &&
              headlight.diffuse[2] <= 10,
          "headlight.diffuse", "in [0, 10] each");
  Require(headlight.tilt_down_deg >= -30 && headlight.tilt_down_deg <= 60,
          "headlight.tilt_down_deg", "in [-30, 60] deg");
}

WheelSpeeds SkidSteerWheelSpeeds(const TwistCommand& twist, const GrizzlyParams& params) {
  // Side speeds of the differential-drive model with the effective track.
  const double half_track = 0.5 * params.effective_track_factor * params.track_m;
  double left = (twist.linear_mps - twist.angular_radps * half_track) / params.wheel_radius_m;
  double right = (twist.linear_mps + twist.angular_radps * half_track) / params.wheel_radius_m;

  // Scale both sides down together when one exceeds the limit.
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > params.max_wheel_speed_radps) {
    const double scale = params.max_wheel_speed_radps / peak;
    left *= scale;
    right *= scale;
  }
  return {.front_left = left, .front_right = right, .rear_left = left, .rear_right = right};
}

TwistCommand SkidSteerTwist(const WheelSpeeds& wheels, const GrizzlyParams& params) {
  const double left = 0.5 * (wheels.front_left + wheels.rear_left) * params.wheel_radius_m;
  const double right = 0.5 * (wheels.front_right + wheels.rear_right) * params.wheel_radius_m;
  return {.linear_mps = 0.5 * (left + right),
          .angular_radps = (right - left) / (params.effective_track_factor * params.track_m)};
}

namespace {

/// The chassis on a free joint, and the mast that carries the stereo camera's housing. Leaves the
/// root body open.
std::string ChassisXml(const GrizzlyParams& p, const StereoRig& rig) {
  const double half_l = 0.5 * p.chassis_length_m;
  const double half_w = 0.5 * p.chassis_width_m;
  const double half_h = 0.5 * p.chassis_height_m;
  const double chassis_top = p.chassis_centre_height_m + half_h;
  const Eigen::Vector3d eye = rig.config().left_position_vehicle;
  const double eye_mid_y = eye.y() - 0.5 * rig.baseline();
  std::ostringstream body;
  body
      << "    <body name=\"" << GrizzlyNames::kRootBody << "\" pos=\"0 0 "
      << MjcfNumber(p.wheel_radius_m + 0.02) << "\">\n"
      << "      <freejoint name=\"" << GrizzlyNames::kRootJoint << "\"/>\n"
      << "      <geom name=\"grizzly_chassis\" type=\"box\" size=\""
      << MjcfVector(half_l, half_w, half_h) << "\" pos=\"0 0 "
      << MjcfNumber(p.chassis_centre_height_m) << "\" mass=\"" << MjcfNumber(p.chassis_mass_kg)
      << "\" material=\"grizzly_paint\" contype=\"2\" conaffinity=\"1\"/>\n"
      << "      <geom name=\"grizzly_mast\" type=\"cylinder\" size=\"0.03\" fromto=\""
      << MjcfVector(eye.x() - 0.08, eye_mid_y, chassis_top) << " "
      << MjcfVector(eye.x() - 0.08, eye_mid_y, eye.z() - 0.04)
      << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" group=\"1\" material=\"grizzly_metal\"/>\n"
      << "      <geom name=\"grizzly_camera_housing\" type=\"box\" size=\""
      << MjcfVector(0.03, 0.5 * rig.baseline() + 0.06, 0.03) << "\" pos=\""
      << MjcfVector(eye.x() - 0.06, eye_mid_y, eye.z())
      << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" group=\"1\" material=\"grizzly_black\"/>\n";
  return body.str();
}

/// The stereo eyes. MuJoCo cameras look along their -z with +y up; xyaxes gives their x and y
/// axes.
std::string CamerasXml(const StereoRig& rig) {
  const Eigen::Matrix3d R = rig.T_vehicle_left().linear();
  const Eigen::Vector3d cam_x = R.col(0);
  const Eigen::Vector3d cam_up = -R.col(1);
  const std::string xyaxes = MjcfVector(cam_x.x(), cam_x.y(), cam_x.z()) + " " +
                             MjcfVector(cam_up.x(), cam_up.y(), cam_up.z());
  const Eigen::Vector3d eye = rig.config().left_position_vehicle;
  const Eigen::Vector3d right_eye = rig.T_vehicle_right().translation();
  std::ostringstream body;
  for (const auto& [name, pos] : {std::pair{GrizzlyNames::kLeftCamera, eye},
                                  std::pair{GrizzlyNames::kRightCamera, right_eye}}) {
    body << "      <camera name=\"" << name << "\" pos=\"" << MjcfVector(pos.x(), pos.y(), pos.z())
         << "\" xyaxes=\"" << xyaxes << "\" fovy=\"" << MjcfNumber(rig.VerticalFovDeg())
         << "\"/>\n";
  }
  return body.str();
}

/// Two spotlights on the front of the chassis, with their lamp housings; the renderer decides
/// when they shine.
std::string HeadlightsXml(const HeadlightConfig& h) {
  const double tilt = h.tilt_down_deg * kDegToRad;
  std::ostringstream body;
  for (const auto& [name, side] : {std::pair{GrizzlyNames::kHeadlightLeft, 1.0},
                                   std::pair{GrizzlyNames::kHeadlightRight, -1.0}}) {
    body << "      <light name=\"" << name << "\" mode=\"fixed\" directional=\"false\" "
         << "castshadow=\"false\" active=\"true\" pos=\""
         << MjcfVector(h.forward_m, side * 0.5 * h.spacing_m, h.height_m) << "\" dir=\""
         << MjcfVector(std::cos(tilt), 0.0, -std::sin(tilt)) << "\" cutoff=\""
         << MjcfNumber(h.cutoff_deg) << "\" exponent=\"" << MjcfNumber(h.exponent)
         << "\" attenuation=\"" << MjcfVector(h.attenuation[0], h.attenuation[1], h.attenuation[2])
         << "\" diffuse=\"" << MjcfVector(h.diffuse[0], h.diffuse[1], h.diffuse[2])
         << "\" ambient=\"0 0 0\" specular=\"0.1 0.1 0.1\"/>\n";
    body << "      <geom name=\"" << name << "_lamp\" type=\"box\" size=\"0.02 0.08 0.05\" pos=\""
         << MjcfVector(h.forward_m - 0.03, side * 0.5 * h.spacing_m, h.height_m)
         << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" group=\"1\" "
            "material=\"grizzly_metal\"/>\n";
  }
  return body.str();
}

/// One wheel `tag` at (x, y) of its parent body: a sphere for contact (one contact point, no edge
/// chatter), a cylinder for looks and a hub marker so that its rotation shows. Robot collision
/// geoms use contype 2 / conaffinity 1: they touch the world but not each other.
std::string WheelXml(const GrizzlyParams& p, const char* tag, double x, double y,
                     const char* indent) {
  std::ostringstream w;
  w << indent << "<body name=\"grizzly_wheel_" << tag << "\" pos=\"" << MjcfVector(x, y, 0)
    << "\">\n"
    << indent << "  <joint name=\"grizzly_wheel_" << tag
    << "\" type=\"hinge\" axis=\"0 1 0\" damping=\"0.5\"/>\n"
    << indent << "  <geom name=\"grizzly_tyre_" << tag << "\" type=\"sphere\" size=\""
    << MjcfNumber(p.wheel_radius_m) << "\" mass=\"" << MjcfNumber(p.wheel_mass_kg)
    << "\" friction=\"" << MjcfNumber(p.wheel_friction)
    << " 0.005 0.0001\" condim=\"3\" contype=\"2\" conaffinity=\"1\" "
    << "group=\"3\" rgba=\"0 0 0 0\"/>\n"
    << indent << "  <geom type=\"cylinder\" size=\"" << MjcfNumber(p.wheel_radius_m) << " "
    << MjcfNumber(0.5 * p.wheel_width_m) << "\" euler=\"90 0 0\" mass=\"0\" contype=\"0\" "
    << "conaffinity=\"0\" group=\"1\" material=\"grizzly_black\"/>\n"
    << indent << "  <geom type=\"box\" size=\""
    << MjcfVector(0.5 * p.wheel_radius_m, 0.5 * p.wheel_width_m + 0.005, 0.04)
    << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" group=\"1\" material=\"grizzly_metal\"/>\n"
    << indent << "</body>\n";
  return w.str();
}

/// The front axle on a passive roll joint, carrying the front wheels; the rear wheels on the
/// chassis. Closes the root body.
std::string AxlesXml(const GrizzlyParams& p) {
  const double half_base = 0.5 * p.wheelbase_m;
  const double half_track = 0.5 * p.track_m;
  std::ostringstream body;
  body
      << "      <body name=\"grizzly_front_axle\" pos=\"" << MjcfVector(half_base, 0, 0) << "\">\n"
      << "        <joint name=\"grizzly_axle_roll\" type=\"hinge\" axis=\"1 0 0\" limited=\"true\" "
      << "range=\"" << MjcfNumber(-p.front_axle_roll_limit_rad) << " "
      << MjcfNumber(p.front_axle_roll_limit_rad) << "\" damping=\"200\" armature=\"1\"/>\n"
      << "        <geom name=\"grizzly_axle_beam\" type=\"box\" size=\""
      << MjcfVector(0.08, half_track - 0.5 * p.wheel_width_m - 0.01, 0.06) << "\" mass=\""
      << MjcfNumber(p.front_axle_mass_kg)
      << "\" contype=\"0\" conaffinity=\"0\" group=\"1\" material=\"grizzly_black\"/>\n"
      << WheelXml(p, "fl", 0, half_track, "        ")
      << WheelXml(p, "fr", 0, -half_track, "        ") << "      </body>\n"
      << WheelXml(p, "rl", -half_base, half_track, "      ")
      << WheelXml(p, "rr", -half_base, -half_track, "      ") << "    </body>\n";
  return body.str();
}

/// Velocity-controlled wheel motors with speed and torque limits.
std::string ActuatorsXml(const GrizzlyParams& p) {
  std::ostringstream actuators;
  const char* tags[] = {"fl", "fr", "rl", "rr"};
  for (int i = 0; i < 4; ++i) {
    actuators << "    <velocity name=\"" << GrizzlyNames::kWheelActuators[i]
              << "\" joint=\"grizzly_wheel_" << tags[i] << "\" kv=\""
              << MjcfNumber(p.wheel_motor_gain) << "\" ctrllimited=\"true\" ctrlrange=\""
              << MjcfNumber(-p.max_wheel_speed_radps) << " " << MjcfNumber(p.max_wheel_speed_radps)
              << "\" forcelimited=\"true\" forcerange=\"" << MjcfNumber(-p.wheel_torque_limit_nm)
              << " " << MjcfNumber(p.wheel_torque_limit_nm) << "\"/>\n";
  }
  return actuators.str();
}

}  // namespace

GrizzlyMjcf MakeGrizzlyMjcf(const GrizzlyParams& params, const StereoRig& rig) {
  params.Validate();
  GrizzlyMjcf mjcf;
  // Materials: yellow body, dark tyres with a light hub marker so that wheel rotation shows.
  mjcf.assets =
      "    <material name=\"grizzly_paint\" rgba=\"0.95 0.72 0.05 1\" specular=\"0.4\" "
      "shininess=\"0.3\"/>\n"
      "    <material name=\"grizzly_black\" rgba=\"0.08 0.08 0.08 1\" specular=\"0.1\"/>\n"
      "    <material name=\"grizzly_metal\" rgba=\"0.55 0.55 0.58 1\" specular=\"0.5\"/>\n";
  mjcf.body = ChassisXml(params, rig) + CamerasXml(rig) + HeadlightsXml(params.headlight) +
              AxlesXml(params);
  mjcf.actuators = ActuatorsXml(params);
  return mjcf;
}

}  // namespace vtrb::robot
