#include "shortcut.hpp"

#include <algorithm>

#include "path_simulation.hpp"

namespace dcgplan::planning {

std::optional<ControllerChain> simulateChain(const control::System& system, control::Worker& worker, const control::State& start,
                                             const std::vector<control::Controller>& controllers, double deadline,
                                             SearchCounters& counters) {
  ControllerChain chain;
  control::State state = start;
  for (const control::Controller& controller : controllers) {
    const control::SimulationResult r = control::simulateController(system, worker, state, controller, false);
    const bool random = controller.kind == control::Controller::Kind::kRandom;
    counters.add(r, state.mode, random ? state.mode : controller.target_mode);
    if (!control::producesState(r.outcome) && !(random && r.outcome == control::Outcome::kTimeout)) return std::nullopt;
    if (r.final_state.t >= deadline) return std::nullopt;
    state = r.final_state;
    chain.controllers.push_back(controller);
    chain.states.push_back(state);
  }
  if (!isGoalState(system, state)) return std::nullopt;
  return chain;
}

std::optional<Shortcut> findShortcut(const control::System& system, control::Worker& worker, const control::State& start,
                                     const ControllerChain& plan, const std::function<bool()>& stop, SearchCounters& counters) {
  const std::size_t n = plan.controllers.size();
  const auto stateBefore = [&](std::size_t k) -> const control::State& { return k == 0 ? start : plan.states[k - 1]; };
  // Blocks [i, j) whose next controller can start where the block begins, most time saved first.
  struct Block {
    std::size_t i, j;
    double saved;
  };
  std::vector<Block> blocks;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const control::Controller& next = plan.controllers[j];
      const int mode = stateBefore(i).mode;
      const bool fits = next.kind == control::Controller::Kind::kRandom ? stateBefore(j).mode == mode
                                                                         : system.graph().adjacent(mode, next.target_mode);
      if (fits) blocks.push_back({i, j, stateBefore(j).t - stateBefore(i).t});
    }
  std::stable_sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) { return a.saved > b.saved; });
  const double best = plan.endTime(start);
  for (const Block& block : blocks) {
    if (stop()) return std::nullopt;
    std::vector<control::Controller> rest(plan.controllers.begin() + static_cast<std::ptrdiff_t>(block.j), plan.controllers.end());
    std::optional<ControllerChain> tail = simulateChain(system, worker, stateBefore(block.i), rest, best, counters);
    if (!tail) continue;
    Shortcut found{block.i, block.j, {}};
    found.chain.controllers.assign(plan.controllers.begin(), plan.controllers.begin() + static_cast<std::ptrdiff_t>(block.i));
    found.chain.states.assign(plan.states.begin(), plan.states.begin() + static_cast<std::ptrdiff_t>(block.i));
    found.chain.controllers.insert(found.chain.controllers.end(), tail->controllers.begin(), tail->controllers.end());
    found.chain.states.insert(found.chain.states.end(), tail->states.begin(), tail->states.end());
    return found;
  }
  return std::nullopt;
}

}  // namespace dcgplan::planning
