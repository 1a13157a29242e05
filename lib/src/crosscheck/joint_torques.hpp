#pragma once
// Joint torques by KDL's recursive Newton-Euler solver on the tree of a stored robot: the torque
// each coordinate needs for q, qd and u under gravity (9.81 m/s^2 down the world's z), with the
// held cube as a solid box of its mass fixed to the tool link where it is held.

#include <Eigen/Geometry>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <memory>
#include <optional>

#include "stored_robot.hpp"

namespace dcgplan::crosscheck {

class JointTorques {
 public:
  JointTorques(const StoredRobot& robot, double object_mass, const Eigen::Vector3d& object_size);

  // `grasp`: the cube's pose in the tool link's frame while this robot holds it.
  Eigen::VectorXd at(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u,
                     const std::optional<Eigen::Isometry3d>& grasp);

 private:
  void hold(const Eigen::Isometry3d& grasp);

  const StoredRobot& robot_;
  double mass_;
  Eigen::Vector3d size_;
  KDL::Vector gravity_;  // in the root link's frame
  std::unique_ptr<KDL::TreeIdSolver_RNE> free_;
  KDL::Tree held_tree_;  // the robot with the cube on its tool, for held_
  std::unique_ptr<KDL::TreeIdSolver_RNE> held_;
  std::optional<Eigen::Isometry3d> held_grasp_;
  KDL::JntArray q_, qd_, qdd_, tau_;
};

}  // namespace dcgplan::crosscheck
