#pragma once
// One trial's motion in its true world: the plan's controllers run closed loop (with replanning),
// or its joint trajectory replayed open loop (docs/execution.md).

#include <cstdint>
#include <string>
#include <vector>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/execute/execute.hpp"
#include "dcgplan/planning/planner.hpp"

namespace dcgplan::execute::detail {

// What every trial shares: the plan and how it is executed.
struct PlanContext {
  const ResultFile& plan;
  const Options& options;
  const ControllerParameters& planned_controller;       // as the plan was simulated
  const std::vector<control::Controller>& controllers;  // the plan's, as executed (executable())
};

// The controllers of a plan as executed: a random motion stops where it stopped in the plan, at
// the latest at the planner's horizon (the executing controllers may run twice as long).
std::vector<control::Controller> executable(std::vector<control::Controller> planned, double planned_horizon);

// A trial's world: the true scenario's system, a worker on it, the start state drawn.
struct TrialWorld {
  const control::System& system;
  control::Worker& worker;
  control::State start;
  Eigen::VectorXd start_offset;  // from the planned start configuration, per joint
};

// How the motion went: the controllers run and the samples recorded (ending with the final
// state), and the failure, if any.
struct Motion {
  planning::PlannedPath executed;
  std::string cause;   // "" when nothing failed
  std::string detail;  // the cause in words
  int replans = 0;
  double replanning_time_s = 0.0;
  bool failed() const { return !cause.empty(); }
  void fail(std::string why, std::string what) {
    if (failed()) return;
    cause = std::move(why);
    detail = std::move(what);
  }
};

// The plan's controllers one after the other from the true start, each until its own end
// condition; with Options::replan, a failure brakes, waits and plans again from the true state.
// `seed` is the trial's (its replans' searches draw from it).
Motion runClosedLoop(const PlanContext& context, const TrialWorld& world, std::uint64_t seed);

// The planned joint accelerations replayed from the true start; the cube changes support only
// where the true cube allows it.
Motion replayOpenLoop(const PlanContext& context, const TrialWorld& world);

}  // namespace dcgplan::execute::detail
