#pragma once
// Grasp frames on the cube: which face the palm takes and along which cube axis the fingers close.

#include <Eigen/Core>
#include <vector>

#include "dcgplan/core/pose.hpp"

namespace dcgplan::control {

// The grasp frame (tool frame in the object frame) for a palm on face `face`, closing along the
// free cube axis nearest to the tool's current orientation; `busy_axes` bit i set = cube axis i is
// used by another support (a resting face, or the other gripper's palm and fingers). Returns false
// if no axis is free.
bool chooseGraspFrame(int face, unsigned busy_axes, const Eigen::Matrix3d& object_rotation,
                      const Eigen::Matrix3d& tool_rotation, Eigen::Matrix3d& grasp_rotation_in_object);

// The palm face and the closing axis (0 x, 1 y, 2 z) of a grasp given as the object's pose in the
// tool frame.
void graspFaces(const Pose& grasp, int& palm_face, int& closing_axis);

// The faces a held object leaves free for another support: all but the palm's and the fingers'.
std::vector<int> freeFaces(const Pose& grasp);

inline int axisOfFace(int face) { return face / 2; }

}  // namespace dcgplan::control
