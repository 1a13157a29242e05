#include "dcgplan/core/pose.hpp"

namespace dcgplan {

PoseVector toPoseVector(const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  PoseVector v;
  v << pose.translation(), q.w(), q.x(), q.y(), q.z();
  return v;
}

Pose fromPoseVector(const PoseVector& v) {
  Pose pose = Pose::Identity();
  pose.translation() = v.head<3>();
  pose.linear() = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized().toRotationMatrix();
  return pose;
}

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d rotationBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

}  // namespace dcgplan
