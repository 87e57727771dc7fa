#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace vtrb {

/// Rigid transform. Convention used throughout the project: `T_a_b` is the pose of frame b
/// expressed in frame a, so that `p_a = T_a_b * p_b`, and `T_a_c = T_a_b * T_b_c`.
using Pose3 = Eigen::Isometry3d;

/// Heading (rotation about +z, radians) of a pose whose z axis is roughly up.
inline double YawOf(const Pose3& T) {
  const Eigen::Vector3d x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

/// A planar pose on the ground: x, y in metres, yaw in radians about +z.
inline Pose3 PlanarPose(double x, double y, double yaw) {
  Pose3 T = Pose3::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace vtrb
