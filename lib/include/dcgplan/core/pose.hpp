#pragma once
// Poses as they appear at the boundaries (scenario, result file): x y z qw qx qy qz.

#include <Eigen/Geometry>

namespace dcgplan {

using Pose = Eigen::Isometry3d;
using PoseVector = Eigen::Matrix<double, 7, 1>;  // x y z qw qx qy qz

PoseVector toPoseVector(const Pose& pose);
Pose fromPoseVector(const PoseVector& v);  // normalises the quaternion

// Roll-pitch-yaw as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy);

// The smallest rotation that turns direction `from` into direction `to` (Eigen's
// Quaterniond::FromTwoVectors). Out of line: its singular value decomposition for opposite
// directions costs about 10 s of compile time in every file that instantiates it.
Eigen::Matrix3d rotationBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace dcgplan
