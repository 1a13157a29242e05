// OMPL's control-based planners behind the Planner interface, on the small problems of the dcg
// search's tests: the same controllers, the same checks, the same result data.
#include <atomic>
#include <catch2/catch.hpp>
#include <set>
#include <stdexcept>
#include <thread>

#include "planning_helpers.hpp"

using namespace dcgplan;
using namespace dcgplan::testing;

namespace {

std::vector<std::string> omplPlanners() {
  std::vector<std::string> names;
  for (const planning::PlannerEntry& planner : planning::planners())
    if (planner.name != "dcg") names.emplace_back(planner.name);
  return names;
}

Recorded plannedWith(const std::string& planner, const control::System& system, planning::PlannerOptions o) {
  o.check_solution = run::solutionCheck(system.scenario(), system.graph());
  planning::Termination termination(o.search.time_limit, o.stop, o.optimize_seconds);
  return record(planning::findPlanner(planner)->make(system, o)->solve(termination), system);
}

}  // namespace

TEST_CASE("the planners offered: dcg first, then OMPL's five, each made by its name") {
  const std::vector<std::string> names = omplPlanners();
  // Each has its own "solves the one-arm problem" test below.
  CHECK(names == std::vector<std::string>{"ompl-rrt", "ompl-kpiece", "ompl-sst", "ompl-est", "ompl-pdst"});
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  for (const std::string& name : names) {
    const std::unique_ptr<planning::Planner> planner = planning::findPlanner(name)->make(system, options(1, 1));
    REQUIRE(planner != nullptr);
    CHECK(planner->name() == name);
    CHECK_FALSE(planning::findPlanner(name)->parallel);
  }
  CHECK(planning::findPlanner("dcg")->parallel);
  CHECK(planning::findPlanner("ompl-prm") == nullptr);
}

namespace {

void solvesOneArm(const std::string& name) {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  const Recorded out = plannedWith(name, system, options(1, 1, 60.0));
  checkSolvedPlan(out, system);
  checkVerifies(out, system);
  CHECK(out.statistics.iterations >=
        out.statistics.controllers_simulated);  // a draw without a target simulates nothing
  CHECK(out.statistics.random_targets_sampled >= 0);
  CHECK(!out.progress.t_wall.empty());
}

}  // namespace

// One test per planner, so that they run in parallel (KPIECE1 grows about 1,200 nodes here, the
// others 30-260).
TEST_CASE("ompl-rrt solves the one-arm problem with a plan that verifies") { solvesOneArm("ompl-rrt"); }
TEST_CASE("ompl-kpiece solves the one-arm problem with a plan that verifies") { solvesOneArm("ompl-kpiece"); }
TEST_CASE("ompl-sst solves the one-arm problem with a plan that verifies") { solvesOneArm("ompl-sst"); }
TEST_CASE("ompl-est solves the one-arm problem with a plan that verifies") { solvesOneArm("ompl-est"); }
TEST_CASE("ompl-pdst solves the one-arm problem with a plan that verifies") { solvesOneArm("ompl-pdst"); }

TEST_CASE("OMPL planners with a fixed seed give bit-identical plans and trees") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions o = options(1, 5, 60.0);
  o.save_tree = true;
  for (const std::string name : {"ompl-kpiece", "ompl-est"}) {
    INFO(name);
    const Recorded a = plannedWith(name, system, o);
    const Recorded b = plannedWith(name, system, o);
    REQUIRE(a.statistics.status == "solved");
    CHECK(a.trajectory.q == b.trajectory.q);
    CHECK(a.trajectory.u == b.trajectory.u);
    CHECK(a.statistics.tree_nodes == b.statistics.tree_nodes);
    REQUIRE(a.tree.has_value());
    REQUIRE(b.tree.has_value());
    CHECK(a.tree->q == b.tree->q);
  }
}

TEST_CASE("an OMPL planner's tree as planner data: the start first, parents before children") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions o = options(1, 2, 60.0);
  o.save_tree = true;
  const Recorded out = plannedWith("ompl-rrt", system, o);
  REQUIRE(out.statistics.status == "solved");
  REQUIRE(out.tree.has_value());
  const TreeData& tree = *out.tree;
  REQUIRE(static_cast<std::int64_t>(tree.parent.size()) == out.statistics.tree_nodes);
  CHECK(tree.parent[0] == -1);
  CHECK(tree.mode[0] == system.startMode());
  CHECK(tree.q.row(0).transpose() == system.startConfiguration());
  for (std::size_t i = 1; i < tree.parent.size(); ++i) {
    REQUIRE(tree.parent[i] >= 0);
    CHECK(tree.parent[i] < static_cast<std::int64_t>(i));
    CHECK(tree.t[i] > tree.t[static_cast<std::size_t>(tree.parent[i])]);  // every controller takes time
  }
  // The plan's final state is a node of the tree.
  const Eigen::Index last = static_cast<Eigen::Index>(out.trajectory.size()) - 1;
  bool found = false;
  for (Eigen::Index i = 0; i < tree.q.rows(); ++i) found = found || tree.q.row(i) == out.trajectory.q.row(last);
  CHECK(found);
}

TEST_CASE("OMPL planners end at the time limit or when stopped, like the dcg search") {
  const Scenario s = scenario("unreachable_goal");
  const control::System system(s);
  const Recorded limited = plannedWith("ompl-sst", system, options(1, 1, 1.5));
  CHECK(limited.statistics.status == "time_limit");
  CHECK(limited.trajectory.size() == 0);
  CHECK(limited.statistics.planning_time_s >= 1.5);
  CHECK(limited.statistics.planning_time_s < 10.0 * 1.5 * timeScale());

  std::atomic<bool> stop{false};
  planning::PlannerOptions o = options(1, 1, 30.0);
  o.stop = &stop;
  std::thread stopper([&stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop.store(true);
  });
  const Recorded stopped = plannedWith("ompl-kpiece", system, o);
  stopper.join();
  CHECK(stopped.statistics.status == "interrupted");
  CHECK(stopped.statistics.planning_time_s < 15.0);
}

TEST_CASE("OMPL planners' parameters: listed with their defaults, set by name, wrong ones refused") {
  const std::vector<planning::PlannerParameter> rrt = planning::findPlanner("ompl-rrt")->parameters();
  const auto goal_bias = std::find_if(rrt.begin(), rrt.end(), [](const auto& p) { return p.name == "goal_bias"; });
  REQUIRE(goal_bias != rrt.end());
  CHECK(std::stod(goal_bias->default_value) == Approx(0.05));
  std::set<std::string> sst;
  for (const planning::PlannerParameter& p : planning::findPlanner("ompl-sst")->parameters()) sst.insert(p.name);
  CHECK(sst.count("selection_radius") == 1);
  CHECK(sst.count("pruning_radius") == 1);
  CHECK(planning::findPlanner("dcg")->parameters().empty());

  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions o = options(1, 1);
  o.parameters = {{"selection_radius", "0.5"}};
  CHECK(planning::findPlanner("ompl-sst")->make(system, o) != nullptr);
  o.parameters = {{"selection_radius", "wide"}};
  CHECK_THROWS_AS(planning::findPlanner("ompl-sst")->make(system, o), std::invalid_argument);
  o.parameters = {{"no_such_parameter", "1"}};
  CHECK_THROWS_WITH(planning::findPlanner("ompl-rrt")->make(system, o),
                    Catch::Contains("no_such_parameter") && Catch::Contains("goal_bias"));
  CHECK_THROWS_AS(planning::findPlanner("dcg")->make(system, o), std::invalid_argument);
}

TEST_CASE("an OMPL planner never reports a plan that fails verification") {
  const Scenario s = scenario("lid_over_goal");
  control::System system(s);
  ignoreLidInBarriers(system);
  std::vector<std::string> findings;
  planning::PlannerOptions o = options(1, 1, 20.0);
  std::atomic<bool> stop{false};
  o.stop = &stop;
  o.on_verify_failure = [&](const std::string& finding) {
    findings.push_back(finding);
    if (findings.size() >= 2) stop = true;
  };
  const Recorded out = plannedWith("ompl-est", system, o);
  const RunStatistics& r = out.statistics;
  const auto named = std::find(r.outcome_names.begin(), r.outcome_names.end(), "verify_failed");
  REQUIRE(named != r.outcome_names.end());
  CHECK(r.outcome_counts[static_cast<std::size_t>(named - r.outcome_names.begin())] ==
        static_cast<std::int64_t>(findings.size()));
  REQUIRE(!findings.empty());  // through the lid is the way the barriers leave open
  for (const std::string& f : findings) CHECK_THAT(f, Catch::Contains("lid"));
  if (r.status == "solved")
    checkVerifies(out, system);
  else
    CHECK(out.trajectory.size() == 0);
}
