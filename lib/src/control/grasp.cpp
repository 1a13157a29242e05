#include "dcgplan/control/grasp.hpp"

#include <Eigen/Geometry>

#include "dcgplan/modes/mode_graph.hpp"

namespace dcgplan::control {

bool chooseGraspFrame(int face, unsigned busy_axes, const Eigen::Matrix3d& object_rotation,
                      const Eigen::Matrix3d& tool_rotation, Eigen::Matrix3d& grasp_rotation_in_object) {
  const Eigen::Vector3d approach = -faceNormal(face);
  double best = 1e9;
  bool found = false;
  for (int axis = 0; axis < 3; ++axis) {
    if (axis == axisOfFace(face) || (busy_axes >> axis) & 1u) continue;
    for (double sign : {1.0, -1.0}) {
      Eigen::Matrix3d frame;
      frame.col(0) = sign * Eigen::Vector3d::Unit(axis);
      frame.col(2) = approach;
      frame.col(1) = frame.col(2).cross(frame.col(0));
      const double angle = Eigen::AngleAxisd(tool_rotation.transpose() * object_rotation * frame).angle();
      if (angle < best) best = angle, grasp_rotation_in_object = frame, found = true;
    }
  }
  return found;
}

void graspFaces(const Pose& grasp, int& palm_face, int& closing_axis) {
  const Eigen::Matrix3d tool_in_object = grasp.linear().transpose();
  const Eigen::Vector3d approach = tool_in_object.col(2);  // = -normal of the palm face
  const Eigen::Vector3d closing = tool_in_object.col(0);
  int axis = 0;
  approach.cwiseAbs().maxCoeff(&axis);
  palm_face = 2 * axis + (approach[axis] < 0 ? 0 : 1);  // approach = -n  =>  n = -approach
  closing.cwiseAbs().maxCoeff(&closing_axis);
}

std::vector<int> freeFaces(const Pose& grasp) {
  int palm_face = 0, closing_axis = 0;
  graspFaces(grasp, palm_face, closing_axis);
  std::vector<int> faces;
  for (int face = 0; face < kNumFaces; ++face)
    if (face != palm_face && axisOfFace(face) != closing_axis) faces.push_back(face);
  return faces;
}

}  // namespace dcgplan::control
