#pragma once
// The motions of an execution outside the controllers (open-loop replay, braking, holding still):
// forward kinematics of the arms, the cube held by a gripper or riding its surface.

#include <vector>

#include "dcgplan/control/state.hpp"
#include "dcgplan/control/system.hpp"
#include "dcgplan/kinematics/algorithms.hpp"

namespace dcgplan::execute::detail {

// Forward kinematics of every robot: the tool poses and the held cube's pose and twist.
class Kinematics {
 public:
  explicit Kinematics(const control::System& system);
  void update(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  Pose tool(int robot) const;
  // The cube held by `robot` at `grasp` (its pose in the tool frame): its pose and twist into `state`.
  void held(int robot, const Pose& grasp, control::State& state) const;

 private:
  const control::System& system_;
  std::vector<kinematics::KinematicData> data_;
};

// Advances a resting cube with its surface by `dt` (its twist is the surface's velocity).
void rideSurface(const control::System& system, double dt, control::State& state);

// Brakes every joint at its acceleration limit until all are at rest, recording the samples.
void brakeToRest(const control::System& system, Kinematics& kinematics, control::State& state,
                 std::vector<control::Sample>& samples);

// Holds the arms still for `seconds` while a resting cube rides its surface.
void holdStill(const control::System& system, Kinematics& kinematics, double seconds, control::State& state,
               std::vector<control::Sample>& samples);

}  // namespace dcgplan::execute::detail
