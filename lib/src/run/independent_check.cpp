#include "independent_check.hpp"

#include <algorithm>
#include <memory>

#include "dcgplan/crosscheck/crosscheck.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/run/plan_record.hpp"

namespace dcgplan::run {

planning::SolutionCheck independentSolutionCheck(const Scenario& scenario, const ModeGraph& graph) {
  auto world = std::make_shared<const ResultFile>(makeResultSkeleton(scenario, graph));
  crosscheck::Options options;
  options.check_torques = scenario.controller.torque_limits;  // a run without them makes no torque promise
  return [world, options](const planning::PlannedPath& path) -> std::optional<planning::SolutionDefect> {
    ResultFile file = *world;  // a copy: the planner's workers check at the same time
    file.trajectory = trajectoryOf(&path, world->trajectory.joint_names);
    const crosscheck::Report report = crosscheck::crosscheckResult(file, options);
    if (report.ok()) return std::nullopt;
    planning::SolutionDefect defect;
    const crosscheck::Violation* first = crosscheck::firstViolation(report);
    if (first != nullptr && first->first_sample >= 0 && !path.samples.empty())
      defect.t = path.samples[std::min(static_cast<std::size_t>(first->first_sample), path.samples.size() - 1)].t;
    defect.finding =
        first ? std::string(crosscheck::kindName(first->kind)) + ": " + first->message : "no violation recorded";
    return defect;
  };
}

}  // namespace dcgplan::run
