// A run as `dcgplan run` and the Python module make it: choices over the scenario's, the checks
// before planning, the outcome as the result file's data.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <map>
#include <tuple>

#include "dcgplan/core/error.hpp"
#include "dcgplan/run/diagnosis.hpp"
#include "dcgplan/run/run.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;

namespace {

Scenario scenario(const std::string& name) {
  return loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "scenarios" / (name + ".yaml"));
}

// DCGPLAN_TEST_TIME_SCALE stretches every time limit (sanitizer builds run several times slower).
double timeScale() {
  const char* scale = std::getenv("DCGPLAN_TEST_TIME_SCALE");
  return scale != nullptr && std::atof(scale) > 0.0 ? std::atof(scale) : 1.0;
}

}  // namespace

TEST_CASE("the run's choices override the scenario's and the paper's preset comes first") {
  run::RunChoices choices;
  choices.seed = 7;
  choices.threads = 1;
  choices.time_limit = 3.0;
  choices.preset = PlannerPreset::kPaper;  // uniform selection and targets, transitions at every expansion
  choices.targets = TargetSampling::kInformed;
  choices.informed_targets = InformedTargets{true, false, false};
  choices.optimize_seconds = 0.5;
  const run::Run prepared(scenario("one_arm"), choices);
  const planning::PlannerOptions& o = prepared.options();
  CHECK(o.search.seed == 7);
  CHECK(o.threads == 1);
  CHECK(o.search.time_limit == 3.0);
  CHECK(o.optimize_seconds == 0.5);
  CHECK(o.search.selection == NodeSelection::kUniform);
  CHECK(o.search.targets == TargetSampling::kInformed);
  CHECK(o.search.informed_targets == InformedTargets{true, false, false});
  CHECK(o.search.repeat_transitions);
  CHECK_FALSE(o.search.shortcut);  // the paper reports its first plan
  CHECK(o.check_solution);         // every plan is verified
  CHECK(prepared.scenario().planner.selection == NodeSelection::kUniform);

  const run::Run defaults(scenario("one_arm"), run::RunChoices{});
  CHECK(defaults.options().search.seed == defaults.scenario().planner.seed);
  CHECK(defaults.options().threads >= 1);
  CHECK(defaults.options().search.selection == NodeSelection::kInformed);
  CHECK(defaults.options().search.shortcut);
  CHECK(defaults.options().search.informed_targets == InformedTargets{});
  run::RunChoices paper_with_shortcuts;
  paper_with_shortcuts.preset = PlannerPreset::kPaper;
  paper_with_shortcuts.shortcut = true;
  CHECK(run::Run(scenario("one_arm"), paper_with_shortcuts).options().search.shortcut);
}

TEST_CASE("a run's settings name what differs from its preset, in words a CSV field can hold") {
  run::RunChoices ours;
  ours.threads = 1;
  const run::Run plain(scenario("one_arm"), ours);
  CHECK(run::settingsDifferingFromPreset(plain.scenario(), plain.options()) == "");
  run::RunChoices changed = ours;
  changed.time_limit = 3.0;
  changed.optimize_seconds = 30.0;
  changed.fail_fast = false;
  changed.informed_targets = InformedTargets{true, false, true};
  const run::Run tuned(scenario("one_arm"), changed);
  CHECK(run::settingsDifferingFromPreset(tuned.scenario(), tuned.options()) ==
        "time_limit=3 optimize=30 informed_targets=goal+grasp fail_fast=0");
  // Against the paper preset, its own choices are no departures; ours are.
  run::RunChoices paper = ours;
  paper.preset = PlannerPreset::kPaper;
  const run::Run as_paper(scenario("one_arm"), paper);
  CHECK(run::settingsDifferingFromPreset(as_paper.scenario(), as_paper.options()) == "");
  paper.shortcut = true;
  paper.preset = PlannerPreset::kPaperStrict;
  const run::Run strict(scenario("one_arm"), paper);
  CHECK(run::settingsDifferingFromPreset(strict.scenario(), strict.options()) == "shortcut=1");
}

TEST_CASE("controller keys set by name come last, and a wrong one is refused with the keys there are") {
  run::RunChoices choices;
  choices.threads = 1;
  choices.preset = PlannerPreset::kPaper;
  choices.controller_parameters = {{"fail_fast", 0.0}, {"skip_kept_apart_pairs", 0.0}};
  const run::Run strict_by_keys(scenario("one_arm"), choices);
  CHECK_FALSE(strict_by_keys.scenario().controller.fail_fast);
  CHECK_FALSE(strict_by_keys.scenario().controller.skip_kept_apart_pairs);
  CHECK(run::settingsDifferingFromPreset(strict_by_keys.scenario(), strict_by_keys.options()) ==
        "fail_fast=0 skip_kept_apart_pairs=0");
  choices.controller_parameters = {{"kp", 100.0}, {"random_motion", 0.0}};
  const run::Run tuned(scenario("one_arm"), choices);
  CHECK(tuned.scenario().controller.kp == 100.0);
  CHECK(tuned.scenario().controller.random_motion == RandomMotion::kTimed);
  choices.controller_parameters = {{"kpp", 1.0}};
  CHECK_THROWS_WITH(run::Run(scenario("one_arm"), choices),
                    Catch::Contains("'kpp': not a controller key (keys: ") && Catch::Contains("skip_kept_apart_pairs"));
  choices.controller_parameters = {{"dt", 0.0}};
  CHECK_THROWS_WITH(run::Run(scenario("one_arm"), choices), Catch::Contains("'dt': expected a positive number"));
  choices.controller_parameters = {{"kd", -1.0}};
  CHECK_THROWS_WITH(run::Run(scenario("one_arm"), choices), Catch::Contains("'kd': expected a number of 0 or more"));
}

TEST_CASE("a run refuses an unknown planner, a parameter the planner lacks and a goal out of reach before planning") {
  run::RunChoices choices;
  choices.planner = "rrt";
  CHECK_THROWS_WITH(run::Run(scenario("one_arm"), choices),
                    Catch::Contains("unknown planner 'rrt' (offered: dcg, ompl-rrt"));
  choices.planner = "ompl-sst";
  choices.planner_parameters = {{"radius", "1"}};
  CHECK_THROWS_WITH(run::Run(scenario("one_arm"), choices), Catch::Contains("ompl-sst has no parameter 'radius'"));
  choices.planner_parameters = {{"selection_radius", "0.3"}};
  choices.threads = 2;
  const run::Run ompl(scenario("one_arm"), choices);
  CHECK(ompl.options().threads == 1);  // OMPL's planners run one thread
  CHECK(ompl.options().parameters.at("selection_radius") == "0.3");
  try {
    run::Run(scenario("unreachable_goal"), run::RunChoices{});
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(!e.diagnostics().empty());
    CHECK(e.diagnostics()[0].line == 20);
    CHECK(e.diagnostics()[0].key == "goal");
  }
}

TEST_CASE("a run solves and records its outcome and a stop flag ends it as interrupted") {
  run::RunChoices choices;
  choices.seed = 1;
  choices.threads = 1;
  choices.time_limit = 30.0 * timeScale();
  const run::Run solving(scenario("one_arm"), choices);
  const run::RunOutcome solved = solving.solve({}, "test");
  REQUIRE(solved.status == planning::PlannerStatus::kSolved);
  CHECK(solved.result.result.status == "solved");
  CHECK(solved.result.info.seed == 1);
  CHECK(solved.result.info.threads == 1);
  CHECK(solved.result.info.command_line == "test");
  CHECK(solved.result.trajectory.size() > 1);
  CHECK(!solved.result.plan.kind.empty());

  const run::Run stopped(scenario("enclosed_goal"), choices);
  std::atomic<bool> stop{true};
  run::RunHooks hooks;
  hooks.stop = &stop;
  const run::RunOutcome interrupted = stopped.solve(hooks, "test");
  CHECK(interrupted.status == planning::PlannerStatus::kInterrupted);
  CHECK(interrupted.result.result.status == "interrupted");
  CHECK(interrupted.result.trajectory.size() == 0);
}

namespace {

// The counts of a run that tried the given transitions, each with its outcomes.
RunStatistics countsOf(const std::vector<std::tuple<int, int, std::map<std::string, int>>>& rows) {
  RunStatistics s;
  for (int o = 0; o < control::kNumOutcomes; ++o)
    s.outcome_names.emplace_back(control::outcomeName(static_cast<control::Outcome>(o)));
  s.outcome_counts.assign(s.outcome_names.size(), 0);
  s.mode_pair_outcomes.setZero(static_cast<Eigen::Index>(rows.size()),
                               static_cast<Eigen::Index>(s.outcome_names.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& [from, to, outcomes] = rows[i];
    s.mode_pair_from.push_back(from);
    s.mode_pair_to.push_back(to);
    for (const auto& [name, count] : outcomes) {
      const auto c = std::find(s.outcome_names.begin(), s.outcome_names.end(), name) - s.outcome_names.begin();
      REQUIRE(c < static_cast<long>(s.outcome_names.size()));
      s.mode_pair_outcomes(static_cast<Eigen::Index>(i), c) += count;
      s.outcome_counts[static_cast<std::size_t>(c)] += count;
    }
  }
  return s;
}

}  // namespace

TEST_CASE("a run without a plan is diagnosed: the step that never succeeded and how its attempts ended") {
  const Scenario enclosed = scenario("enclosed_goal");  // one arm A; the goal on the table, under a lid
  const control::System system(enclosed);
  const ModeGraph& graph = system.graph();
  const int start = system.startMode();
  const int grasp = graph.neighbours(start).front();  // a mode of A's gripper
  REQUIRE(graph.isGrasp(grasp));

  SECTION("never grasped: the grasp's outcomes, explained for the robot that grasps") {
    const std::string d =
        run::diagnoseNoPlan(system, countsOf({{start, grasp, {{"unreachable", 69}, {"hopeless", 31}}}}));
    CHECK_THAT(d, Catch::Contains("the cube reached 1 of " + std::to_string(graph.numModes()) + " modes (" +
                                  graph.mode(start).name + ")"));
    CHECK_THAT(d, Catch::Contains("never succeeded is A grasping the cube from table (" + graph.mode(start).name +
                                  " -> " + graph.mode(grasp).name +
                                  "): in 100 attempts as follows: 69 % could not reach a grasp pose"));
    CHECK_THAT(d, Catch::Contains("too close to A's base"));
    CHECK_THAT(d, Catch::Contains("31 % stopped getting closer to the target"));
    CHECK_THAT(d, Catch::Contains("(hopeless)"));
  }
  SECTION("grasped, never put down in the region: the placement is named") {
    const std::string d = run::diagnoseNoPlan(system, countsOf({{start, grasp, {{"switched", 5}, {"no_grasp", 1}}},
                                                                {grasp, start, {{"hopeless", 3}, {"switched", 1}}}}));
    CHECK_THAT(d, Catch::Contains("the cube reached 2 of"));
    CHECK_THAT(d,
               Catch::Contains("never put down inside the goal region. The last step, A placing the cube on table (" +
                               graph.mode(grasp).name + " -> " + graph.mode(start).name +
                               "), ended in 4 attempts as follows: 75 %"));
    CHECK_THAT(d, Catch::Contains("25 % put the cube down on table outside the goal region (switched)"));
  }
  SECTION("of two placements, the one whose attempts got under way, not the one a grasp's fingers always covered") {
    std::vector<int> goal_placements;  // from the grasp mode into goal modes
    for (int m : graph.neighbours(grasp))
      if (std::find(system.goalModes().begin(), system.goalModes().end(), m) != system.goalModes().end())
        goal_placements.push_back(m);
    REQUIRE(goal_placements.size() >= 2);
    const int covered = goal_placements[0], blocked = goal_placements[1];
    const std::string d =
        run::diagnoseNoPlan(system, countsOf({{start, grasp, {{"switched", 5}}},
                                              {grasp, covered, {{"no_grasp", 40}, {"hopeless", 2}}},
                                              {grasp, blocked, {{"hopeless", 9}, {"collision", 1}}}}));
    CHECK_THAT(d, Catch::Contains("(" + graph.mode(grasp).name + " -> " + graph.mode(blocked).name +
                                  "), ended in 10 attempts as follows: 90 %"));
  }
  SECTION("nothing tried: said so") {
    const std::string d = run::diagnoseNoPlan(system, countsOf({}));
    CHECK_THAT(d, Catch::Contains("never tried"));
  }
}

TEST_CASE("a run that ends without a plan stores its diagnosis in the result") {
  run::RunChoices choices;
  choices.threads = 1;
  choices.time_limit = 0.5 * timeScale();
  const run::Run prepared(scenario("enclosed_goal"), choices);
  const run::RunOutcome outcome = prepared.solve(run::RunHooks{}, "test");
  REQUIRE(outcome.status != planning::PlannerStatus::kSolved);
  CHECK_THAT(outcome.result.result.diagnosis, Catch::StartsWith("the cube reached "));
  choices.time_limit = 30 * timeScale();
  const run::RunOutcome solved = run::Run(scenario("one_arm"), choices).solve(run::RunHooks{}, "test");
  REQUIRE(solved.status == planning::PlannerStatus::kSolved);
  CHECK(solved.result.result.diagnosis.empty());
}
