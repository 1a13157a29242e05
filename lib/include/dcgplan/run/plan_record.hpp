#pragma once
// A planner's outcome (planning::PlanOutcome, in the planner's own terms) as the result file's
// data: /result, /trajectory, /plan, /tree and /progress. Every planner's outcome is written the
// same way, so `info`, `verify` and the sweep scripts read them all alike.

#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/planning/planner.hpp"

namespace dcgplan {

// Fills file.result, .trajectory, .plan, .tree (with a saved tree) and .progress; `joint_names`
// are the system's ("robot/joint").
void recordOutcome(const planning::PlanOutcome& outcome, const std::vector<std::string>& joint_names, ResultFile& file);

// The samples of a plan as /trajectory (empty, with J columns, for no plan).
TrajectoryData trajectoryOf(const planning::PlannedPath* path, const std::vector<std::string>& joint_names);

// The controllers of /plan, as the planner simulated them (kind, target configuration or mode,
// duration): simulated one after the other from the start state, they give the plan again.
std::vector<control::Controller> planControllers(const PlanData& plan);

}  // namespace dcgplan
