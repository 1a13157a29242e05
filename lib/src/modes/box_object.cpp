#include "dcgplan/modes/box_object.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

namespace dcgplan {

std::string_view BoxObject::faceName(int face) {
  static constexpr std::string_view kNames[kFaceCount] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  if (!isFace(face)) throw std::out_of_range("cube face index out of range");
  return kNames[face];
}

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
