// Shortcutting a plan: dropping a block of controllers and simulating the rest from where it
// began (lib/src/planning/shortcut.hpp).
#include <catch2/catch.hpp>

#include "../../lib/src/planning/path_simulation.hpp"
#include "../../lib/src/planning/shortcut.hpp"
#include "planning_helpers.hpp"

using namespace dcgplan;
using namespace dcgplan::testing;

namespace {

std::vector<control::Controller> controllersOf(const planning::PlannedPath& path) {
  std::vector<control::Controller> out;
  for (const planning::PlannedController& c : path.controllers) out.push_back(c.controller);
  return out;
}

}  // namespace

TEST_CASE("a detour inserted into a plan is found and dropped, and the shorter plan still ends in the goal") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  const planning::PlanOutcome planned_outcome = planning::plan(system, options(1, 1));
  REQUIRE(planned_outcome.status == planning::PlannerStatus::kSolved);
  const std::vector<control::Controller> original = controllersOf(*planned_outcome.path);

  // Before the plan's first random controller (in a grasp mode) insert another random motion in
  // the same mode: the joints of the start configuration, elsewhere than where the plan goes.
  std::size_t k = 0;
  while (k < original.size() && !original[k].isRandom()) ++k;
  REQUIRE(k < original.size());
  std::vector<control::Controller> padded = original;
  padded.insert(padded.begin() + static_cast<std::ptrdiff_t>(k),
                control::Controller::random(system.startConfiguration()));

  control::Worker worker(system);
  planning::SearchCounters counters;
  const control::State start = control::startState(system);
  const double inf = std::numeric_limits<double>::infinity();
  const std::optional<planning::ControllerChain> with_detour =
      planning::simulateChain(system, worker, start, padded, inf, counters);
  const std::optional<planning::ControllerChain> without =
      planning::simulateChain(system, worker, start, original, inf, counters);
  REQUIRE(with_detour.has_value());
  REQUIRE(without.has_value());
  REQUIRE(with_detour->endTime(start) > without->endTime(start));
  CHECK(counters.controllers == static_cast<std::int64_t>(padded.size() + original.size()));

  const std::optional<planning::Shortcut> found = planning::findShortcut(
      system, worker, start, *with_detour, [] { return false; }, counters);
  REQUIRE(found.has_value());
  CHECK(found->first_dropped <= k);  // the block holds the detour
  CHECK(found->first_kept > k);
  const planning::ControllerChain& shorter = found->chain;
  REQUIRE(shorter.controllers.size() == shorter.states.size());
  CHECK(shorter.controllers.size() < padded.size());
  CHECK(shorter.endTime(start) < with_detour->endTime(start));
  CHECK(planning::isGoalState(system, shorter.states.back()));
  // The new chain is a plan of the method: simulated again from the start it ends where it says.
  const std::optional<planning::ControllerChain> again =
      planning::simulateChain(system, worker, start, shorter.controllers, inf, counters);
  REQUIRE(again.has_value());
  CHECK(again->endTime(start) == shorter.endTime(start));
  // And it passes the verifier.
  const planning::PlannedPath path = planning::simulatePath(system, start, shorter.controllers);
  CHECK_FALSE(run::solutionCheck(s, system.graph())(path).has_value());
}

TEST_CASE("a shortcut search asked to stop returns nothing, and a chain past its deadline is refused") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  const planning::PlanOutcome planned_outcome = planning::plan(system, options(1, 1));
  REQUIRE(planned_outcome.status == planning::PlannerStatus::kSolved);
  control::Worker worker(system);
  planning::SearchCounters counters;
  const control::State start = control::startState(system);
  const std::vector<control::Controller> controllers = controllersOf(*planned_outcome.path);
  const std::optional<planning::ControllerChain> chain =
      planning::simulateChain(system, worker, start, controllers, std::numeric_limits<double>::infinity(), counters);
  REQUIRE(chain.has_value());
  CHECK_FALSE(
      planning::simulateChain(system, worker, start, controllers, chain->endTime(start) / 2, counters).has_value());
  // Simulated no further than the deadline, a chain that ends before it is the same chain.
  const std::optional<planning::ControllerChain> tight =
      planning::simulateChain(system, worker, start, controllers, chain->endTime(start) + 0.005, counters);
  REQUIRE(tight.has_value());
  REQUIRE(tight->states.size() == chain->states.size());
  for (std::size_t k = 0; k < chain->states.size(); ++k) CHECK(tight->states[k].q == chain->states[k].q);
  CHECK(tight->controllers.back().duration == controllers.back().duration);  // stored as given, not capped
  CHECK_FALSE(planning::findShortcut(
                  system, worker, start, *chain, [] { return true; }, counters)
                  .has_value());
}

TEST_CASE("shortcuts, with and without an optimisation window: never slower than the first plan, and verified") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions unshortened = options(1, 1);
  unshortened.search.shortcut = false;
  const Recorded first = planned(system, unshortened);
  REQUIRE(first.statistics.status == "solved");

  // Without a window: the first plan shortened until no shortcut helps, found after the first.
  const Recorded shortened = planned(system, options(1, 1));
  checkSolvedPlan(shortened, system);
  checkVerifies(shortened, system);
  CHECK(shortened.statistics.execution_time_s <= first.statistics.execution_time_s);
  CHECK(shortened.statistics.first_solution_time_s <= shortened.statistics.planning_time_s);
  // Deterministic: the same seed gives the same shortened plan.
  CHECK(planned(system, options(1, 1)).trajectory.q == shortened.trajectory.q);

  planning::PlannerOptions o = options(1, 1);
  o.optimize_seconds = 2.0;
  const Recorded optimized = planned(system, o);
  checkSolvedPlan(optimized, system);
  checkVerifies(optimized, system);
  CHECK(optimized.statistics.execution_time_s <= shortened.statistics.execution_time_s);
}
