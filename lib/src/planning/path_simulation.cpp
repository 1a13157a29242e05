#include "path_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace dcgplan::planning {

bool isGoalState(const control::System& system, const control::State& state) {
  return system.inGoal(state.mode, state.object_pose, system.scenario().planner.goal_margin);
}

PlannedPath simulatePath(const control::System& system, const control::State& start,
                         const std::vector<control::Controller>& controllers) {
  control::Worker worker(system);
  PlannedPath path;
  control::State state = start;
  for (const control::Controller& controller : controllers) {
    control::SimulationResult r = control::simulateController(system, worker, state, controller, true);
    path.controllers.push_back({controller, state.mode, r.final_state.mode, state.t, r.final_state.t});
    path.samples.insert(path.samples.end(), std::make_move_iterator(r.samples.begin()),
                        std::make_move_iterator(r.samples.end()));
    state = r.final_state;
  }
  path.samples.push_back(
      control::sampleOf(state, Eigen::VectorXd::Zero(system.numJoints())));  // the final state, at rest
  return path;
}

std::size_t controllerAt(const PlannedPath& path, double t) {
  const std::size_t last = path.controllers.empty() ? 0 : path.controllers.size() - 1;
  if (std::isnan(t)) return last;
  for (std::size_t k = 0; k < path.controllers.size(); ++k)
    if (t < path.controllers[k].t_end) return k;
  return last;
}

}  // namespace dcgplan::planning
