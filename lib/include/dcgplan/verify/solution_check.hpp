#pragma once
// The verifier as the planner's solution check (planning::PlannerOptions::check_solution): every
// candidate plan is checked as `dcgplan verify` checks a result file, before it counts.

#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::verify {

// The checks of verifyResult on the world of `scenario` and the modes of `graph`; a defect names
// the earliest violation (its time, "kind: message"). Safe to call from several threads.
planning::SolutionCheck solutionCheck(const Scenario& scenario, const ModeGraph& graph);

}  // namespace dcgplan::verify
