#pragma once
// Why a run ended without a plan, in words a user can act on: the modes the cube reached, the
// first transition of the mode graph's shortest route to the goal that never succeeded, and how
// its attempts ended, each cause explained (docs/planner.md, "When a run finds no plan").

#include <string>

#include "dcgplan/control/system.hpp"
#include "dcgplan/io/result_data.hpp"

namespace dcgplan::run {

// From the counts of a run (outcome_names and the per-mode-pair rows of `statistics`); one
// paragraph, no trailing newline. Meant for runs without a plan: for a solved run it says only
// that the goal was reached.
std::string diagnoseNoPlan(const control::System& system, const RunStatistics& statistics);

}  // namespace dcgplan::run
