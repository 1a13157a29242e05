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

}  // namespace dcgplan
