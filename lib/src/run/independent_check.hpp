#pragma once
// The independent verifier (dcgplan::crosscheck) as the planner's solution check: every candidate
// plan checked as `dcgplan verify --independent` checks a result file, before it counts.

#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::run {

// The checks of crosscheck::crosscheckResult on the world of `scenario` and the modes of `graph`
// (torques only when the scenario has torque limits, as run::solutionCheck); a defect names the
// earliest violation (its time, "kind: message"). Safe to call from several threads: each call
// builds its own models.
planning::SolutionCheck independentSolutionCheck(const Scenario& scenario, const ModeGraph& graph);

}  // namespace dcgplan::run
