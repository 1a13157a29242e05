#pragma once
// The plan as a robot driver takes it (docs/viewer.md, "Trajectories for a robot driver"): per
// robot, the time-parameterised joint trajectory (t, q, q̇, q̈ per joint) at a chosen rate, in the
// fields of ROS's trajectory_msgs/JointTrajectory (YAML) and as CSV, plus the gripper events.
//
//   for (const auto& [name, text] : view::jointTrajectoryFiles(result, 250.0))
//     view::writeFileAtomically(folder / name, text);

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "dcgplan/io/result_data.hpp"

namespace dcgplan::view {

// The joints resampled at `rate` samples per second from t = 0 to the trajectory's end (the last
// sample at the end). Between two samples of the plan every joint moves at the constant
// acceleration (q̇[k+1] - q̇[k]) / dt, as the plan's double integrator did, so a resampled point
// lies on the planned motion: at the plan's own times it is the plan's sample, and velocities and
// accelerations stay within the limits the plan keeps. rate <= 0: the plan's own samples.
struct ResampledJoints {
  Eigen::VectorXd t;
  Eigen::MatrixXd q, qd, qdd;  // samples x joints, the trajectory's joint order
};
ResampledJoints resampleJoints(const TrajectoryData& trajectory, double rate);

// When a gripper takes or lets go of the object: the trajectory's mode switches as events.
struct GripperEvent {
  double t = 0.0;
  std::string robot;
  std::string event;  // "grasp" | "release"
  std::string from_mode, to_mode;
};
std::vector<GripperEvent> gripperEvents(const ResultFile& result);

// The files, by name, for a folder: ROBOT.yaml (trajectory_msgs/JointTrajectory: joint_names
// as in the URDF, points with positions, velocities, accelerations, time_from_start {sec,
// nanosec}) and ROBOT.csv (t, then q, qd, qdd per joint) for each robot, and gripper_events.yaml
// and gripper_events.csv. Throws InputError for a result without a trajectory.
std::vector<std::pair<std::string, std::string>> jointTrajectoryFiles(const ResultFile& result, double rate);

}  // namespace dcgplan::view
