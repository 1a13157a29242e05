#include "dcgplan/modes/box_object.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan {

std::string_view BoxObject::faceName(int face) { return objectFaceName(face); }

Eigen::Vector3d BoxObject::faceNormal(int face) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  normal[axisOfFace(face)] = (face % 2 == 0) ? 1.0 : -1.0;
  return normal;
}

int BoxObject::restingFace(const Eigen::Vector3d& down) {
  int best = 0;
  for (int face = 1; face < kFaceCount; ++face)
    if (faceNormal(face).dot(down) > faceNormal(best).dot(down)) best = face;
  return best;
}

Eigen::Matrix3d BoxObject::restingRotation(int face, double yaw, const Eigen::Matrix3d& surface_rotation) {
  // In the surface's frame: the face's normal turned onto -z, then about z to the yaw.
  const Eigen::Matrix3d down = rotationBetween(faceNormal(face), -Eigen::Vector3d::UnitZ());
  const double turn = yaw - GoalSpec::yawOn(down, Eigen::Matrix3d::Identity());
  return surface_rotation * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
}

Eigen::Matrix3d BoxObject::graspFrame(int face, int closing_axis, double sign) {
  Eigen::Matrix3d frame;
  frame.col(0) = sign * Eigen::Vector3d::Unit(closing_axis);
  frame.col(2) = -faceNormal(face);
  frame.col(1) = frame.col(2).cross(frame.col(0));
  return frame;
}

std::vector<int> BoxObject::freeFaces(int palm_face, int closing_axis) {
  std::vector<int> faces;
  for (int face = 0; face < kFaceCount; ++face)
    if (face != palm_face && axisOfFace(face) != closing_axis) faces.push_back(face);
  return faces;
}

}  // namespace dcgplan
