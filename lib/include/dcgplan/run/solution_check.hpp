#pragma once
// The verifier as the planner's solution check (planning::PlannerOptions::check_solution): every
// candidate plan is checked as `dcgplan verify` checks a result file, before it counts.

#include <optional>

#include "dcgplan/control/state.hpp"
#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::run {

// The checks of verifyResult on the world of `scenario` and the modes of `graph`; a defect names
// the earliest violation (its time, "kind: message"). Safe to call from several threads.
// With `start`, plans start there instead of at the scenario's start (a replan from the state an
// execution reached: dcgplan execute --replan); its configuration must be at rest.
planning::SolutionCheck solutionCheck(const Scenario& scenario, const ModeGraph& graph,
                                      const std::optional<control::State>& start = std::nullopt);

}  // namespace dcgplan::run
