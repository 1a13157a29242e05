#pragma once
// The hybrid state s = (σ, q, q̇, t) of docs/planner.md and the trajectory samples the controllers
// produce.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dcgplan/core/pose.hpp"

namespace dcgplan::control {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct State {
  int mode = 0;
  Eigen::VectorXd q;   // J stacked joint positions of all robots
  Eigen::VectorXd qd;  // J
  double t = 0.0;
  Pose object_pose = Pose::Identity();
  Vector6d object_twist = Vector6d::Zero();  // world: linear velocity at the centre, angular
  // In a grasp mode: the object's pose in the holding robot's tool frame, captured at the moment
  // of grasping and constant while held.
  Pose grasp = Pose::Identity();
};

// One control step: the state at its start and the input applied during it.
struct Sample {
  double t = 0.0;
  int mode = 0;
  Eigen::VectorXd q, qd, u;
  PoseVector object_pose;
  Vector6d object_twist;
};

// The sample of a state with the input applied from it.
inline Sample sampleOf(const State& state, const Eigen::Ref<const Eigen::VectorXd>& u) {
  return {state.t, state.mode, state.q, state.qd, u, toPoseVector(state.object_pose), state.object_twist};
}

// The state a sample starts from; a held cube keeps `grasp` (a sample does not record it).
inline State stateOf(const Sample& sample, const Pose& grasp) {
  State state;
  state.mode = sample.mode;
  state.q = sample.q;
  state.qd = sample.qd;
  state.t = sample.t;
  state.object_pose = fromPoseVector(sample.object_pose);
  state.object_twist = sample.object_twist;
  state.grasp = grasp;
  return state;
}

// Why a controller simulation ended. The first three produce a usable new state.
enum class Outcome : std::uint8_t {
  kConverged,     // a random controller reached its target (or came to rest near it)
  kStalled,       // a random controller made no more progress (a constraint holds it back)
  kSwitched,      // a transition reached the target mode's manifold and switched mode
  kCollision,     // a distance fell below the tolerance
  kInfeasibleQp,  // no input satisfies the constraints
  kObjectLost,    // the object left its surface's extent (e.g. the end of the belt)
  kLimit,         // a joint limit could not be kept
  kHopeless,      // a transition's residual stopped shrinking
  kTimeout,       // the horizon ran out
  kNoGrasp,       // no grasp variant with free finger faces exists for this transition
  kUnreachable,   // the grasp pose is out of the robot's reach (inverse kinematics fails)
  kVerifyFailed,  // counted by the planner: a plan through this controller failed verification
};
inline constexpr int kNumOutcomes = 12;
const char* outcomeName(Outcome outcome);  // "converged", "stalled", ..., snake_case
inline bool producesState(Outcome o) {
  return o == Outcome::kConverged || o == Outcome::kStalled || o == Outcome::kSwitched;
}

}  // namespace dcgplan::control
