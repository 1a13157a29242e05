#pragma once
// Synthetic, physically consistent result files for the io and verify tests: the world of a
// benchmark scenario and a trajectory in which the robots move as exact double integrators with
// piecewise-constant accelerations (so q, qd and u agree to rounding), while the cube rests on
// its support or is carried rigidly by a gripper (pose and twist from forward kinematics).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace dcgplan::testing {

std::string scenarioPath(const std::string& name);

struct Synthetic {
  Scenario scenario;
  ResultFile result;
};

Synthetic skeleton(const std::string& scenario_name);

int modeIndex(const ResultFile& r, const std::string& name);

// Column of "robot/joint" in the trajectory.
int column(const ResultFile& r, const std::string& joint);

Eigen::VectorXd startConfiguration(const ResultFile& r);

// Joint trajectory from the start configuration: every joint moves by delta[j] with a symmetric
// triangular velocity profile (constant acceleration for `ramp` steps, constant deceleration for
// `ramp` steps), then holds for `hold` steps. Exact integration of the double integrator:
// q+ = q + dt qd + dt^2/2 u, qd+ = qd + dt u, with u[k] the acceleration from t[k] to t[k+1].
void setJointMotion(ResultFile& r, const Eigen::VectorXd& delta, int ramp, int hold, double dt = 0.01);

// The cube rests at its start pose on its start support for the whole trajectory.
void setCubeResting(ResultFile& r);

// Robot `robot_index`'s tool pose and twist at sample k (forward kinematics of the stored q, qd).
struct ToolState {
  Pose pose;
  Eigen::Vector3d v, w;
};

ToolState toolState(const ResultFile& r, int robot_index, Eigen::Index k);

// The cube held by robot `robot_index` with its +z face against the palm (the tool's z axis goes
// into that face) and its centre at the tool frame, for the whole trajectory; the world's object
// start pose and support are changed to match (as if the scenario started with the cube in hand).
void setCubeHeld(ResultFile& r, int robot_index);

// Moves the goal box around the cube's final position (a synthetic trajectory does not solve the
// benchmark; this keeps the goal check meaningful for the rest).
void goalAroundFinalCube(ResultFile& r);

// The joints of `scenario_name` move by `delta` (ramp and hold as setJointMotion) while the cube
// rests on its start surface; the goal is put around the cube's final position.
Synthetic restingCubeMotion(const std::string& scenario_name, const Eigen::VectorXd& delta, int ramp, int hold);

// Arm A turns joint_1 by -0.5 rad and joint_4 by -0.2 rad in 1 s and holds 0.5 s; B stands still;
// the cube rests on the table. 151 samples, passes every check.
Synthetic benchmark1Clean();

// Both arms of benchmark 3 sweep every joint back and forth for 30 s (3000 samples) while the cube
// rests on the table; passes every check. A long trajectory for verify's tests and benchmark.
Synthetic benchmark3LongSweep();

// Robot `robot_index`'s configuration (its own joints) that puts the tool frame at `target`, by
// damped least squares from `seed` (test fixture only; throws if it does not converge).
Eigen::VectorXd toolIk(const ResultFile& r, int robot_index, const Pose& target, Eigen::VectorXd q);

// A trajectory built move by move: each move goes from the current configuration to a target
// with a triangular velocity profile (exact double integration), then holds; every sample gets
// the mode of its move.
struct MotionBuilder {
  ResultFile& r;
  double dt = 0.01;
  std::vector<Eigen::VectorXd> q, qd, u;
  std::vector<int> mode;

  MotionBuilder(ResultFile& result, int start_mode);
  // Moves to `target` (all joints) in 2 * ramp steps, then holds `hold` steps, in mode `m`.
  void move(const Eigen::VectorXd& target, int ramp, int hold, int m);
  // Writes the trajectory; the cube rests where it is in placement modes and is carried rigidly
  // (grasp captured at the first grasp sample) in grasp modes of robot `robot_index`. At a
  // release it is put exactly at rest on the surface (height and tilt), as the planner does.
  void finish(int robot_index);
};

// Benchmark 1: A picks the cube from the table (palm on its +z face, fingers closing along x),
// lifts it 8 cm, puts it down 10 cm further along +y and withdraws; B stands still. The cube is
// released `release_height` above its resting height, so it settles by that much. The goal box is
// moved around the final cube.
Synthetic pickAndPlace(double release_height = 0.0);

}  // namespace dcgplan::testing
