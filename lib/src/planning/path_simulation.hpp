#pragma once
// What every planner behind the Planner interface does with a chain of controllers it found.

#include <vector>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/system.hpp"
#include "dcgplan/planning/planner.hpp"

namespace dcgplan::planning {

// Whether a state ends the task: a goal mode (the cube resting on a goal surface) with the cube's
// centre in the goal region, the scenario's planner.goal_margin inside it.
bool isGoalState(const control::System& system, const control::State& state);

// Re-simulates `controllers` one after the other from `start` (simulation is deterministic, so
// this is the motion the planner saw), recording their samples, and ends with the final state
// (zero input).
PlannedPath simulatePath(const control::System& system, const control::State& start,
                         const std::vector<control::Controller>& controllers);

// The controller of `path` that was running at time t, or the last one when t is NaN or after
// the end.
std::size_t controllerAt(const PlannedPath& path, double t);

}  // namespace dcgplan::planning
