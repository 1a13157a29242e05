#include "dcgplan/run/solution_check.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <memory>

#include "dcgplan/io/result_file.hpp"
#include "dcgplan/run/plan_record.hpp"
#include "dcgplan/verify/verify.hpp"

namespace dcgplan::run {

namespace {

// The skeleton's start made `start`: the robots' configurations, the cube's pose and support.
void startAt(const control::State& start, ResultFile& file) {
  Eigen::Index offset = 0;
  for (RobotWorldData& robot : file.world.robots) {
    robot.start = start.q.segment(offset, robot.start.size());
    offset += robot.start.size();
  }
  file.world.object_start_pose = toPoseVector(start.object_pose);
  file.world.object_start_support = at(file.modes.support, start.mode);
}

}  // namespace

planning::SolutionCheck solutionCheck(const Scenario& scenario, const ModeGraph& graph,
                                      const std::optional<control::State>& start) {
  ResultFile skeleton = makeResultSkeleton(scenario, graph);
  if (start) startAt(*start, skeleton);
  auto world = std::make_shared<const ResultFile>(std::move(skeleton));
  verify::Options options;
  options.check_torques = scenario.controller.torque_limits;  // a run without them makes no torque promise
  return [world, options](const planning::PlannedPath& path) -> std::optional<planning::SolutionDefect> {
    ResultFile file = *world;  // a copy: the planner's workers check at the same time
    file.trajectory = trajectoryOf(&path, world->trajectory.joint_names);
    const verify::Report report = verify::verifyResult(file, options);
    if (report.ok()) return std::nullopt;
    planning::SolutionDefect defect;
    const verify::Violation* first = verify::firstViolation(report);
    if (first != nullptr && first->first_sample >= 0 && !path.samples.empty())
      defect.t = path.samples[std::min(static_cast<std::size_t>(first->first_sample), path.samples.size() - 1)].t;
    defect.finding =
        first ? std::string(verify::kindName(first->kind)) + ": " + first->message : "no violation recorded";
    return defect;
  };
}

}  // namespace dcgplan::run
