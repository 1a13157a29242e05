// The planner end to end on small problems (seconds, not minutes).
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <thread>

#include "instrumented.hpp"
#include "planning_helpers.hpp"

using namespace dcgplan;
using namespace dcgplan::testing;

TEST_CASE("one arm moves the cube into the goal region") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  const Recorded out = planned(system, options(1, 1));
  REQUIRE(out.statistics.status == "solved");
  checkSolvedPlan(out, system);
  CHECK(!out.tree.has_value());
}

TEST_CASE("one thread and a fixed seed give bit-identical plans") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions o = options(1, 7);
  o.save_tree = true;
  const Recorded a = planned(system, o);
  const Recorded b = planned(system, o);
  REQUIRE(a.statistics.status == "solved");
  CHECK(a.trajectory.q == b.trajectory.q);
  CHECK(a.trajectory.u == b.trajectory.u);
  CHECK(a.trajectory.object_pose == b.trajectory.object_pose);
  CHECK(a.statistics.tree_nodes == b.statistics.tree_nodes);
  CHECK(a.statistics.control_steps == b.statistics.control_steps);
  REQUIRE(a.tree.has_value());
  CHECK(a.tree->parent == b.tree->parent);
  CHECK(static_cast<std::int64_t>(a.tree->parent.size()) == a.statistics.tree_nodes);
  CHECK(a.tree->parent[0] == -1);
  for (std::size_t i = 1; i < a.tree->parent.size(); ++i) CHECK(a.tree->parent[i] < static_cast<std::int64_t>(i));
  // Another seed explores differently.
  const Recorded c = planned(system, options(1, 8));
  CHECK((c.statistics.control_steps != a.statistics.control_steps || c.trajectory.size() != a.trajectory.size()));
}

TEST_CASE("two threads solve the small problem too, and so does uniform node selection") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions o = options(2, 3);
  CHECK(planned(system, o).statistics.status == "solved");
  // Minutes under a sanitizer; uniform selection runs there in the paper's-loop test below.
  if (test::kInstrumented) return;
  o.threads = 1;
  o.search.selection = NodeSelection::kUniform;
  CHECK(planned(system, o).statistics.status == "solved");
}

TEST_CASE("an unreachable goal ends at the time limit with an empty trajectory") {
  const Scenario s = scenario("unreachable_goal");
  const control::System system(s);
  const Recorded out = planned(system, options(2, 1, 1.5));
  CHECK(out.statistics.status == "time_limit");
  CHECK(out.trajectory.size() == 0);
  CHECK(out.trajectory.q.cols() == system.numJoints());
  CHECK(out.plan.kind.empty());
  CHECK(std::isnan(out.statistics.execution_time_s));
  CHECK(out.statistics.planning_time_s >= 1.5);
  CHECK(out.statistics.planning_time_s <
        10.0 * 1.5 * timeScale());  // stops at the limit (loose: the machine may be busy)
  CHECK(!out.progress.t_wall.empty());
}

TEST_CASE("a stop request ends the search as interrupted") {
  const Scenario s = scenario("unreachable_goal");
  const control::System system(s);
  std::atomic<bool> stop{false};
  planning::PlannerOptions o = options(2, 1, 30.0);
  o.stop = &stop;
  std::thread stopper([&stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop.store(true);
  });
  const Recorded out = planned(system, o);
  stopper.join();
  CHECK(out.statistics.status == "interrupted");
  CHECK(out.statistics.planning_time_s < 15.0);  // well before the 30 s limit
  CHECK(out.statistics.tree_nodes >= 1);
}

TEST_CASE("the termination condition: the time limit, the stop flag, the optimisation window") {
  using planning::PlannerStatus;
  std::atomic<bool> stop{false};
  planning::Termination limit(0.2, &stop);
  limit.start();
  CHECK_FALSE(limit.shouldStop(NAN));
  CHECK(limit.statusAtEnd(false) == PlannerStatus::kFailed);  // before the limit: nothing left to do
  CHECK(limit.statusAtEnd(true) == PlannerStatus::kSolved);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  CHECK(limit.shouldStop(NAN));
  CHECK(limit.statusAtEnd(false) == PlannerStatus::kTimeLimit);
  CHECK_FALSE(limit.interrupted());
  stop.store(true);
  CHECK(limit.shouldStop(NAN));
  CHECK(limit.interrupted());
  CHECK(limit.statusAtEnd(true) == PlannerStatus::kInterrupted);

  planning::Termination window(60.0, nullptr, 0.2);
  window.start();
  const double first = window.elapsed();
  CHECK_FALSE(window.shouldStop(NAN));
  CHECK_FALSE(window.shouldStop(first));  // the window has just begun
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  CHECK_FALSE(window.shouldStop(NAN));  // no solution: only the time limit ends it
  CHECK(window.shouldStop(first));

  CHECK(std::string(planning::statusName(PlannerStatus::kSolved)) == "solved");
  CHECK(std::string(planning::statusName(PlannerStatus::kTimeLimit)) == "time_limit");
  CHECK(std::string(planning::statusName(PlannerStatus::kInterrupted)) == "interrupted");
  CHECK(std::string(planning::statusName(PlannerStatus::kFailed)) == "failed");
}

TEST_CASE("planners by name: the search behind the interface is the one plan() runs") {
  REQUIRE(planning::planners().front().name == "dcg");
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  CHECK(planning::findPlanner("no-such-planner") == nullptr);
  planning::PlannerOptions checked = options(1, 1);
  checked.check_solution = run::solutionCheck(s, system.graph());
  const std::unique_ptr<planning::Planner> planner = planning::findPlanner("dcg")->make(system, checked);
  REQUIRE(planner != nullptr);
  CHECK(planner->name() == "dcg");
  planning::Termination termination(20.0 * timeScale());
  const Recorded out = record(planner->solve(termination), system);
  const Recorded reference = planned(system, options(1, 1));
  REQUIRE(out.status == planning::PlannerStatus::kSolved);
  CHECK(out.statistics.status == "solved");
  CHECK(out.statistics.tree_nodes == reference.statistics.tree_nodes);
  CHECK(out.trajectory.q == reference.trajectory.q);
  // Its own termination condition decides, not the options' limit: a set stop flag ends it at once.
  std::atomic<bool> stop{true};
  planning::Termination stopped(20.0, &stop);
  const Recorded interrupted = record(planner->solve(stopped), system);
  CHECK(interrupted.status == planning::PlannerStatus::kInterrupted);
  CHECK(interrupted.statistics.status == "interrupted");
  CHECK(interrupted.statistics.tree_nodes == 1);
}

TEST_CASE("the clock starts when solve() starts, not when the termination condition is made") {
  const Scenario s = scenario("unreachable_goal");
  const control::System system(s);
  const std::unique_ptr<planning::Planner> planner = planning::findPlanner("dcg")->make(system, options(1, 1));
  REQUIRE(planner != nullptr);
  const double limit = 0.5 * timeScale();
  planning::Termination termination(limit);
  std::this_thread::sleep_for(std::chrono::duration<double>(limit + 0.1));
  const Recorded out = record(planner->solve(termination), system);
  CHECK(out.statistics.status == "time_limit");
  CHECK(out.statistics.planning_time_s >= limit);
  CHECK(out.statistics.tree_nodes > 1);  // it searched for the whole limit after solve() began
}

TEST_CASE("optimizing keeps searching and never returns a slower plan") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  // One thread and a seed: the window starts from the plan the run without it returns, however
  // slow the machine (the window is not stretched: a short one must not cut that plan short).
  for (const double window : {1e-4, 1.0}) {
    const Recorded first = planned(system, options(1, 2));
    planning::PlannerOptions o = options(1, 2);
    o.optimize_seconds = window;
    const Recorded better = planned(system, o);
    REQUIRE(first.statistics.status == "solved");
    REQUIRE(better.statistics.status == "solved");
    INFO("window " << window << " s");
    CHECK(better.statistics.execution_time_s <= first.statistics.execution_time_s);
    CHECK(better.statistics.first_execution_time_s == first.statistics.first_execution_time_s);
    CHECK(better.statistics.planning_time_s >= better.statistics.first_solution_time_s + 0.9 * window);
  }
}

TEST_CASE("branch and bound: once a plan is found no node in the goal is expanded, without it they are") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  // Children of the nodes in the goal (everything below such a node ends later than it).
  const auto goalNodeChildren = [&](bool prune) {
    planning::PlannerOptions o = options(1, 2);
    o.optimize_seconds = 1.0 * timeScale();  // as many expansions as in an uninstrumented second
    o.save_tree = true;
    o.search.prune = prune;
    const planning::PlanOutcome out = planning::plan(system, o);
    REQUIRE(out.status == planning::PlannerStatus::kSolved);
    REQUIRE(out.tree.has_value());
    const std::vector<planning::TreeNode>& tree = *out.tree;
    const std::vector<int>& goal_modes = system.goalModes();
    const auto inGoal = [&](const planning::TreeNode& n) {
      return std::find(goal_modes.begin(), goal_modes.end(), n.mode) != goal_modes.end() &&
             system.inGoalRegion(n.object_pose.translation());
    };
    int children = 0, later = 0;
    for (const planning::TreeNode& n : tree)
      if (n.parent >= 0 && inGoal(tree[static_cast<std::size_t>(n.parent)])) ++children;
    for (const planning::TreeNode& n : tree) later += n.t > out.statistics.execution_time_s ? 1 : 0;
    INFO("prune " << prune << ": " << tree.size() << " nodes, " << later << " later than the best plan");
    return children;
  };
  CHECK(goalNodeChildren(true) == 0);
  CHECK(goalNodeChildren(false) > 0);
}

TEST_CASE("a plan that fails verification is never a solution: it is discarded and the search goes on") {
  const Scenario s = scenario("lid_over_goal");
  control::System system(s);
  ignoreLidInBarriers(system);

  planning::PlannerOptions o = options(1, 1, 15.0);
  std::vector<std::string> findings;
  // Two rejected plans show that the search went on after the first; then it may stop.
  std::atomic<bool> stop{false};
  o.stop = &stop;
  o.on_verify_failure = [&](const std::string& finding) {
    findings.push_back(finding);
    if (findings.size() >= 2) stop = true;
  };
  const Recorded out = planned(system, o);

  const RunStatistics& r = out.statistics;
  const auto named = std::find(r.outcome_names.begin(), r.outcome_names.end(), "verify_failed");
  REQUIRE(named != r.outcome_names.end());
  const std::int64_t rejected = r.outcome_counts[static_cast<std::size_t>(named - r.outcome_names.begin())];
  CHECK(rejected >= 1);
  CHECK(findings.size() == static_cast<std::size_t>(rejected));
  for (const std::string& f : findings) CHECK_THAT(f, Catch::Contains("collision") && Catch::Contains("lid"));
  // Whatever the search ends with, a reported solution passes the verifier.
  if (r.status == "solved") {
    ResultFile file = makeResultSkeleton(s, system.graph());
    file.trajectory = out.trajectory;
    CHECK(verify::verifyResult(file).ok());
  } else {
    CHECK(out.trajectory.size() == 0);
  }
}

TEST_CASE("the solution check decides what counts: without one a plan through the lid is a solution") {
  const Scenario s = scenario("lid_over_goal");
  control::System system(s);
  ignoreLidInBarriers(system);
  // No check: the first plan that reaches the goal, through the lid, is the solution.
  const planning::PlanOutcome unchecked = planning::plan(system, options(1, 1, 15.0));
  REQUIRE(unchecked.status == planning::PlannerStatus::kSolved);
  REQUIRE(unchecked.path.has_value());
  CHECK(unchecked.statistics.outcomes[static_cast<std::size_t>(control::Outcome::kVerifyFailed)] == 0);
  // The verifier, as the check, finds what the barriers were told to ignore, at a time on the plan.
  const planning::SolutionCheck check = run::solutionCheck(s, system.graph());
  const std::optional<planning::SolutionDefect> defect = check(*unchecked.path);
  REQUIRE(defect.has_value());
  CHECK_THAT(defect->finding, Catch::Contains("collision") && Catch::Contains("lid"));
  REQUIRE_FALSE(std::isnan(defect->t));
  CHECK(defect->t >= 0.0);
  CHECK(defect->t <= unchecked.statistics.execution_time_s);
}

TEST_CASE("with verification, a reported solution passes the verifier") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  const Recorded out = planned(system, options(2, 3));
  REQUIRE(out.statistics.status == "solved");
  checkVerifies(out, system);
}

TEST_CASE("the paper's loop: uniform targets drawn until they satisfy the mode, transitions at every expansion") {
  const Scenario s = scenario("one_arm");
  const control::System system(s);
  planning::PlannerOptions o = options(1, 4, 3.0);
  o.search.selection = NodeSelection::kUniform;
  o.search.targets = TargetSampling::kUniform;
  o.search.min_random_duration = 0.0;
  o.search.shortcut = false;  // as the preset: shortened plans would add states of their own
  o.search.prune = false;
  o.save_tree = true;
  o.search.repeat_transitions = true;
  // Which (state, mode) transitions the search simulates: each at most once.
  std::map<std::vector<double>, int> simulated;
  o.on_transition = [&](const control::State& from, int to_mode, const control::SimulationResult&) {
    std::vector<double> key{static_cast<double>(from.mode), static_cast<double>(to_mode), from.t};
    key.insert(key.end(), from.q.data(), from.q.data() + from.q.size());
    key.insert(key.end(), from.qd.data(), from.qd.data() + from.qd.size());
    ++simulated[key];
  };
  const Recorded paper = planned(system, o);
  o.on_transition = nullptr;
  REQUIRE(!simulated.empty());
  int repeated = 0;
  for (const auto& [key, times] : simulated) repeated += times > 1;
  CHECK(repeated == 0);
  const RunStatistics& st = paper.statistics;
  // At least one draw per iteration; some draws put the arm into the table and are refused.
  CHECK(st.random_targets_sampled >= st.iterations);
  CHECK(st.random_targets_rejected > 0);
  CHECK(st.random_targets_rejected < st.random_targets_sampled);
  // The control steps are accounted for per mode pair.
  std::int64_t steps = 0;
  for (std::int64_t n : st.mode_pair_steps) steps += n;
  CHECK(steps == st.control_steps);
  CHECK(st.mode_pair_steps.size() == st.mode_pair_from.size());
  // Later expansions add the states that transitions reached at the first one again: siblings
  // with equal states. Without repetition a transition's state appears once under its parent.
  const auto duplicates = [](const TreeData& tree) {
    int count = 0;
    for (std::size_t i = 1; i < tree.parent.size(); ++i)
      for (std::size_t j = 1; j < i; ++j)
        if (tree.parent[i] == tree.parent[j] && tree.mode[i] == tree.mode[j] &&
            tree.mode[i] != tree.mode[static_cast<std::size_t>(tree.parent[i])] &&
            tree.q.row(static_cast<Eigen::Index>(i)) == tree.q.row(static_cast<Eigen::Index>(j)))
          ++count;
    return count;
  };
  REQUIRE(paper.tree.has_value());
  CHECK(duplicates(*paper.tree) > 0);
  // A node and its copies (equal states) have the same transitions, simulated once and copied
  // under every copy: the states they reached are the same under each.
  const TreeData& tree = *paper.tree;
  const auto state = [&](std::size_t i) {
    std::vector<double> v{static_cast<double>(tree.mode[i]), tree.t[static_cast<Eigen::Index>(i)]};
    for (Eigen::Index k = 0; k < tree.q.cols(); ++k) v.push_back(tree.q(static_cast<Eigen::Index>(i), k));
    return v;
  };
  std::map<std::vector<double>, std::vector<std::size_t>> copies;  // state -> nodes
  for (std::size_t i = 1; i < tree.parent.size(); ++i) copies[state(i)].push_back(i);
  // Expanded nodes (a random motion added a child) and the states their transitions reached; the
  // expansion that was running when time ran out may have been cut short.
  std::map<std::size_t, std::set<std::vector<double>>> reached;
  for (std::size_t i = 1; i < tree.parent.size(); ++i) {
    const auto p = static_cast<std::size_t>(tree.parent[i]);
    if (tree.mode[i] != tree.mode[p])
      reached[p].insert(state(i));
    else
      reached[p];
  }
  reached.erase(static_cast<std::size_t>(tree.parent.back()));
  int compared = 0;
  for (const auto& [key, nodes] : copies) {
    const std::set<std::vector<double>>* first = nullptr;
    for (std::size_t node : nodes) {
      const auto found = reached.find(node);
      if (found == reached.end()) continue;  // not expanded
      if (first == nullptr)
        first = &found->second;
      else {
        CHECK(found->second == *first);
        compared += !first->empty();
      }
    }
  }
  CHECK(compared > 0);
  o.search.repeat_transitions = false;
  const Recorded once = planned(system, o);
  REQUIRE(once.tree.has_value());
  CHECK(duplicates(*once.tree) == 0);
}
