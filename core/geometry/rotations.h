// rotations.h — the one roll-pitch-yaw convention graspd reads and writes: Gazebo's SDF
// <pose> and URDF's <origin rpy> (R = Rz(yaw)·Ry(pitch)·Rx(roll), radians, fixed axes), the
// sweeps' start orientations, the server's pose parameters. Pure; thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspd {

// Composed in double precision, returned as float (the scene's precision).
inline Eigen::Matrix3f rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix()
      .cast<float>();
}

}  // namespace graspd
