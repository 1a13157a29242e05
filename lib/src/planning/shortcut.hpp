#pragma once
// Shortcutting a plan (docs/planner.md, "Anytime optimisation"): a plan is a chain of
// controllers, and a controller is a feedback law, so the later part of a chain also runs from an
// earlier state. Dropping a block of controllers — random motions that only move the arms about,
// or a detour through other modes — or cutting a random motion short, and simulating the rest
// from there gives another plan of the method; it counts when it still ends in the goal, and
// sooner.

#include <functional>
#include <optional>
#include <vector>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/system.hpp"
#include "search_counters.hpp"

namespace dcgplan::planning {

// A chain of controllers from a start state and the state each one ended in.
struct ControllerChain {
  std::vector<control::Controller> controllers;
  std::vector<control::State> states;  // states[k]: where controllers[k] ended
  double endTime(const control::State& start) const { return states.empty() ? start.t : states.back().t; }
};

// Simulates `controllers` one after the other from `start`. None when one of them ends without a
// state the search would keep (a random motion may run out of its horizon), when a state is
// reached after `deadline`, or when the last state is not in the goal. Every simulation is
// counted in `counters`.
std::optional<ControllerChain> simulateChain(const control::System& system, control::Worker& worker,
                                             const control::State& start,
                                             const std::vector<control::Controller>& controllers, double deadline,
                                             SearchCounters& counters);

// What one shortcut changed: the first controller dropped or cut short, and the first one kept
// as it was.
struct Shortcut {
  std::size_t first_dropped = 0, first_kept = 0;
  ControllerChain chain;  // the whole new chain from the start
};

// The first shortcut of `plan` that ends in the goal sooner, trying those that would save the most
// time first. A block may be dropped when the controller after it can start from the state before
// it: a random controller in the same mode, a transition to a neighbouring mode. A random motion
// that another controller follows may be cut short (Controller::duration), so that the next one
// takes over while the arms still move. `stop` is asked between simulations.
std::optional<Shortcut> findShortcut(const control::System& system, control::Worker& worker,
                                     const control::State& start, const ControllerChain& plan,
                                     const std::function<bool()>& stop, SearchCounters& counters);

}  // namespace dcgplan::planning
