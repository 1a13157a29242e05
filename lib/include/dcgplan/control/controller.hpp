#pragma once
// Constraint-based controllers (docs/planner.md): at every control period one QP in the
// joint accelerations u keeps the current mode's constraints (collision barriers, joint limits)
// and, for a transition, steers towards the target mode's constraints through slack variables.
//
//   Controller random = Controller::random(target_q);          // randomController(σ)
//   Controller move = Controller::transition(to_mode);          // transitionController(σ, σ')
//   SimulationResult r = simulateController(system, worker, state, move);   // simulateController
//
// A Worker holds every mutable buffer (kinematics, collision scene, QP); give each thread one.

#include <memory>
#include <optional>
#include <random>
#include <variant>
#include <vector>

#include "dcgplan/control/state.hpp"
#include "dcgplan/control/system.hpp"

namespace dcgplan::control {

// A controller is one of two laws; the simulation runs either through the same interface
// (controller_model.hpp), so it knows no kind.
struct Controller {
  // randomController(σ): towards a configuration of the same mode.
  struct Random {
    Eigen::VectorXd target_q;  // the target configuration (J); joints to hold = their start values
  };
  // transitionController(σ, σ'): towards the constraints of an adjacent mode.
  struct Transition {
    int target_mode = -1;
  };
  std::variant<Random, Transition> law;
  // Stop after this many seconds, wherever the motion is (0: run until the controller ends by
  // itself, within the horizon). Shortcuts cut a random motion short so that the next controller
  // takes over while the arms still move, and stop simulating a chain at the time of the plan it
  // should beat.
  double duration = 0.0;

  static Controller random(Eigen::VectorXd target) { return {Random{std::move(target)}, 0.0}; }
  static Controller transition(int to_mode) { return {Transition{to_mode}, 0.0}; }

  bool isRandom() const { return std::holds_alternative<Random>(law); }
  const Eigen::VectorXd& targetConfiguration() const { return std::get<Random>(law).target_q; }
  int targetMode() const { return std::get<Transition>(law).target_mode; }
  // The mode the controller ends in when it starts in `from_mode` (a random motion stays in it).
  int endMode(int from_mode) const { return isRandom() ? from_mode : targetMode(); }
  // Whether an outcome leaves a state to go on from: a random motion cut at its duration does too.
  bool leavesState(Outcome outcome) const {
    return producesState(outcome) || (isRandom() && outcome == Outcome::kTimeout);
  }
};

struct SimulationStatistics {
  std::int64_t control_steps = 0;
  std::int64_t qp_solves = 0;
  double qp_time_s = 0.0;
  std::int64_t distance_queries = 0;
  double kinematics_time_s = 0.0;  // forward kinematics of all robots and the object
  double distance_time_s = 0.0;    // the collision scene's distance queries
};

struct SimulationResult {
  Outcome outcome = Outcome::kTimeout;
  State final_state;            // where it ended: a state to go on from when producesState(outcome)
  std::vector<Sample> samples;  // one per control step, from the start state (excluded: final)
  SimulationStatistics statistics;
};

class Worker {
 public:
  explicit Worker(const System& system);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // The controllers see a cube that rests on a surface through measurements with Gaussian noise
  // of `sigma` m per axis, drawn anew every control step from a stream seeded with `seed`, and
  // filtered with `filter_gain` (SensingNoise, sensing.hpp). The true cube is not moved
  // (execution in a world that differs from the plan's). sigma 0: exact sensing (default).
  void setObjectSensingNoise(double sigma, std::uint64_t seed, double filter_gain = 1.0);

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// The start state of the scenario (mode, configuration, object pose at rest, t = 0).
State startState(const System& system);

// Integrates the closed loop from `start` until the controller ends (see Outcome). Deterministic:
// the same inputs give bit-identical results. Set `record` to false to skip keeping samples.
SimulationResult simulateController(const System& system, Worker& worker, const State& start,
                                    const Controller& controller, bool record = true);

// What is wrong with a state as a start state: "" when it is valid, else e.g. "A/link_3 and
// obstacle/lower_wall are 0.004 m apart (margin 0.010)" or "A/joint_2 is outside its limits".
std::string checkStartState(const System& system, Worker& worker, const State& state);

// Whether a configuration satisfies the constraints of its mode, as the paper's random controller
// demands of its target: the joints inside their limits, every body pair that the barriers keep
// apart at least its margin apart (a held cube moves with its gripper), a held cube above every
// surface under it. Evaluates `state` (sets the object's pose in a grasp mode).
bool satisfiesMode(const System& system, Worker& worker, State& state);

// The scenario's start state checked the same way, as a diagnostic at the scenario value that is
// wrong (robots[i].start[j], robots[i].start or object.start_pose): what `validate` and `run`
// report before any planning.
std::optional<Diagnostic> startStateDiagnostic(const System& system);

// Whether the task is within reach: some robot's tool reaches the goal region (the cube resting
// over its middle; the position only) and the cube's start (on a moving surface, some point of its
// way, the position only; on a still one, the full pose of some grasp the planner could choose and
// its pre-grasp pose, by inverse kinematics of position and orientation). Diagnostics at `goal`
// and `object.start_pose`; empty when both are reachable. Collisions are left to the planner.
std::vector<Diagnostic> reachDiagnostics(const System& system);

}  // namespace dcgplan::control
