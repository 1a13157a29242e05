#include "shortcut.hpp"

#include <algorithm>
#include <cmath>

#include "path_simulation.hpp"

namespace dcgplan::planning {

namespace {

// Where a random motion is cut: at these fractions of the time it took.
constexpr double kCutFractions[] = {0.4, 0.6, 0.8};

}  // namespace

std::optional<ControllerChain> simulateChain(const control::System& system, control::Worker& worker,
                                             const control::State& start,
                                             const std::vector<control::Controller>& controllers, double deadline,
                                             SearchCounters& counters) {
  ControllerChain chain;
  control::State state = start;
  for (const control::Controller& controller : controllers) {
    // Nothing that ends after the deadline counts: simulate no further than it.
    const double budget = deadline - state.t;
    if (budget <= 0.0) return std::nullopt;
    control::Controller capped = controller;
    if (std::isfinite(budget))
      capped.duration = controller.duration > 0.0 ? std::min(controller.duration, budget) : budget;
    const control::SimulationResult r = control::simulateController(system, worker, state, capped, false);
    counters.add(r, state.mode, controller.endMode(state.mode));
    if (!controller.leavesState(r.outcome)) return std::nullopt;
    if (r.final_state.t >= deadline) return std::nullopt;
    state = r.final_state;
    chain.controllers.push_back(controller);
    chain.states.push_back(state);
  }
  if (!isGoalState(system, state)) return std::nullopt;
  return chain;
}

std::optional<Shortcut> findShortcut(const control::System& system, control::Worker& worker,
                                     const control::State& start, const ControllerChain& plan,
                                     const std::function<bool()>& stop, SearchCounters& counters) {
  const std::size_t n = plan.controllers.size();
  const auto stateBefore = [&](std::size_t k) -> const control::State& { return k == 0 ? start : plan.states[k - 1]; };
  // Edits, most time saved first: simulate from the state before controller i the controllers
  // from j on, after `cut` if there is one.
  struct Edit {
    std::size_t i = 0, j = 0;
    std::optional<control::Controller> cut;
    double saved = 0.0;
  };
  std::vector<Edit> edits;
  // A block [i, j) dropped, when its next controller can start where the block begins.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const control::Controller& next = plan.controllers[j];
      const int mode = stateBefore(i).mode;
      const bool fits =
          next.isRandom() ? stateBefore(j).mode == mode : system.graph().adjacent(mode, next.targetMode());
      if (fits) edits.push_back({i, j, std::nullopt, stateBefore(j).t - stateBefore(i).t});
    }
  // A random motion cut short, so that the next controller takes over while the arms still move
  // instead of from rest at the motion's target.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!plan.controllers[i].isRandom()) continue;
    const double duration = plan.states[i].t - stateBefore(i).t;
    for (double fraction : kCutFractions) {
      control::Controller cut = plan.controllers[i];
      cut.duration = fraction * duration;
      if (cut.duration >= system.scenario().controller.dt) edits.push_back({i, i + 1, cut, duration - cut.duration});
    }
  }
  std::stable_sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.saved > b.saved; });
  const double best = plan.endTime(start);
  for (const Edit& edit : edits) {
    if (stop()) return std::nullopt;
    std::vector<control::Controller> rest;
    if (edit.cut) rest.push_back(*edit.cut);
    rest.insert(rest.end(), plan.controllers.begin() + static_cast<std::ptrdiff_t>(edit.j), plan.controllers.end());
    std::optional<ControllerChain> tail = simulateChain(system, worker, stateBefore(edit.i), rest, best, counters);
    if (!tail) continue;
    Shortcut found{edit.i, edit.j, {}};
    found.chain.controllers.assign(plan.controllers.begin(),
                                   plan.controllers.begin() + static_cast<std::ptrdiff_t>(edit.i));
    found.chain.states.assign(plan.states.begin(), plan.states.begin() + static_cast<std::ptrdiff_t>(edit.i));
    found.chain.controllers.insert(found.chain.controllers.end(), tail->controllers.begin(), tail->controllers.end());
    found.chain.states.insert(found.chain.states.end(), tail->states.begin(), tail->states.end());
    return found;
  }
  return std::nullopt;
}

}  // namespace dcgplan::planning
