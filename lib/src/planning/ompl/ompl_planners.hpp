#pragma once
// OMPL's control-based planners behind the Planner interface (docs/planner.md, "OMPL's planners").

#include <memory>
#include <string_view>
#include <vector>

#include "dcgplan/planning/planner.hpp"

namespace dcgplan::planning {

// "ompl-rrt", "ompl-kpiece", "ompl-sst", "ompl-est", "ompl-pdst".
std::vector<std::string_view> omplPlannerNames();
// The planner `name` of that list (nullptr for another name). Throws std::invalid_argument for a
// parameter in options.parameters that the planner does not have.
std::unique_ptr<Planner> makeOmplPlanner(std::string_view name, const control::System& system, const PlannerOptions& options);
// The parameters of OMPL's planner `name` (its ParamSet) with their defaults.
std::vector<PlannerParameter> omplPlannerParameters(std::string_view name);

}  // namespace dcgplan::planning
