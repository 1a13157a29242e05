#pragma once
// Inverse kinematics of one robot's tool frame by damped least squares, within joint limits.
// Used to pick informed random-controller targets (e.g. "the held cube above the goal region")
// and by tests; collisions are left to the controllers that then steer towards the result.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dcgplan/control/system.hpp"
#include "dcgplan/kinematics/algorithms.hpp"

namespace dcgplan::control {

struct IkTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // of the tool frame's origin, world
  // Desired world direction of the tool's z axis (the approach axis); zero: any orientation.
  Eigen::Vector3d approach = Eigen::Vector3d::Zero();
  // The tool-frame axis that `approach` is for (another one, e.g. to turn a held box's face).
  Eigen::Vector3d tool_axis = Eigen::Vector3d::UnitZ();
  // Desired world orientation of the whole tool frame (overrides approach when set).
  bool full_orientation = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

struct IkOptions {
  int max_iterations = 100;
  double position_tolerance = 1e-3;  // m
  double angle_tolerance = 0.01;     // rad
  double damping = 0.05;
  double limit_margin = 0.05;  // rad kept from position limits
};

// Starting from `q` (the robot's joints only, size nq; overwritten with the result), returns
// whether the target was reached within tolerance.
bool solveIk(const RobotSystem& robot, kinematics::KinematicData& data, const IkTarget& target, Eigen::VectorXd& q,
             const IkOptions& options = {});

}  // namespace dcgplan::control
