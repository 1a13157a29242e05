#pragma once
// OMPL's control-based planners behind the Planner interface (docs/planner.md, "OMPL's planners").

#include <memory>
#include <string_view>
#include <vector>

#include "dcgplan/planning/planner.hpp"

namespace dcgplan::planning {

// The registry's entries of "ompl-rrt", "ompl-kpiece", "ompl-sst", "ompl-est", "ompl-pdst": single
// threaded, their parameters OMPL's ParamSet of each.
std::vector<PlannerEntry> omplPlanners();

}  // namespace dcgplan::planning
