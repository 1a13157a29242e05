#pragma once
// What the planning tests share: scenarios, options, a planner's outcome as the result file
// holds it, and the checks every reported plan must pass whichever planner found it.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>

#include "dcgplan/io/result_file.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/run/plan_record.hpp"
#include "dcgplan/run/solution_check.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"

namespace dcgplan::testing {

inline Scenario scenario(const std::string& name) {
  return loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "scenarios" / (name + ".yaml"));
}

// DCGPLAN_TEST_TIME_SCALE stretches every time limit (sanitizer builds run several times slower).
inline double timeScale() {
  const char* scale = std::getenv("DCGPLAN_TEST_TIME_SCALE");
  return scale != nullptr && std::atof(scale) > 0.0 ? std::atof(scale) : 1.0;
}

inline planning::PlannerOptions options(int threads, std::uint64_t seed, double time_limit = 20.0) {
  planning::PlannerOptions o;
  o.threads = threads;
  o.search.seed = seed;
  o.search.time_limit = time_limit * timeScale();
  return o;
}

// A planner's outcome as the result file holds it (io::recordOutcome), with its typed status.
struct Recorded {
  planning::PlannerStatus status = planning::PlannerStatus::kFailed;
  RunStatistics statistics;
  TrajectoryData trajectory;
  PlanData plan;
  std::optional<TreeData> tree;
  ProgressData progress;
};

inline Recorded record(const planning::PlanOutcome& outcome, const control::System& system) {
  ResultFile file;
  recordOutcome(outcome, system.jointNames(), file);
  return {outcome.status, file.result, file.trajectory, file.plan, file.tree, file.progress};
}

// planning::plan with every candidate solution verified, as `dcgplan run` plans.
inline Recorded planned(const control::System& system, planning::PlannerOptions o) {
  o.check_solution = run::solutionCheck(system.scenario(), system.graph());
  return record(planning::plan(system, o), system);
}

// Fault injection: no barrier keeps anything out of the lid over the goal (the scenario's first
// obstacle), so the controllers reach the goal through it; the verifier still checks the lid.
inline void ignoreLidInBarriers(control::System& system) {
  const geometry::BodyId lid = system.obstacleBody(0);
  std::vector<geometry::BodyPair> through_lid;
  for (geometry::BodyId body = 0; body < system.sceneDescription()->bodyCount(); ++body)
    if (body != lid) through_lid.push_back({std::min(body, lid), std::max(body, lid)});
  system.ignoreInBarriersForTesting(through_lid);
}

// A solved outcome is a well-formed plan: it starts at the scenario's start, advances by dt,
// ends resting in the goal region, its modes and controllers chain up along the mode graph, and
// its statistics add up.
inline void checkSolvedPlan(const Recorded& out, const control::System& system) {
  const Scenario& s = system.scenario();
  REQUIRE(out.statistics.status == "solved");
  const TrajectoryData& t = out.trajectory;
  const auto N = static_cast<Eigen::Index>(t.size());
  REQUIRE(N > 10);
  CHECK(t.q.rows() == N);
  CHECK(t.q.cols() == system.numJoints());
  CHECK(t.joint_names == system.jointNames());
  // Starts at the scenario's start, at t = 0, and time advances by dt.
  CHECK(t.t[0] == 0.0);
  CHECK(t.q.row(0).transpose() == system.startConfiguration());
  CHECK(t.mode.front() == system.startMode());
  for (Eigen::Index i = 1; i < N; ++i) CHECK(t.t[i] - t.t[i - 1] == Approx(s.controller.dt).margin(1e-9));
  // Ends resting in the goal region, the cube's centre inside the box.
  const Eigen::Vector3d final_centre = t.object_pose.row(N - 1).head<3>().transpose();
  CHECK(system.inGoalRegion(final_centre));
  CHECK(std::find(system.goalModes().begin(), system.goalModes().end(), t.mode.back()) != system.goalModes().end());
  CHECK(out.statistics.execution_time_s == Approx(t.t[N - 1]));
  // Consecutive modes are equal or neighbours in the mode graph; the plan's rows chain up.
  for (std::size_t i = 1; i < t.mode.size(); ++i)
    if (t.mode[i] != t.mode[i - 1]) CHECK(system.graph().adjacent(t.mode[i - 1], t.mode[i]));
  const PlanData& p = out.plan;
  REQUIRE(!p.kind.empty());
  CHECK(p.t_start[0] == 0.0);
  for (std::size_t k = 0; k < p.kind.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    if (k > 0) CHECK(p.t_start[row] == p.t_end[row - 1]);
    if (p.kind[k] == "random") {
      CHECK(p.from_mode[k] == p.to_mode[k]);
      CHECK(p.target_q.row(row).allFinite());
    } else {
      CHECK(p.kind[k] == "transition");
      CHECK(system.graph().adjacent(p.from_mode[k], p.to_mode[k]));
      CHECK(p.target_q.row(row).array().isNaN().all());
    }
  }
  CHECK(p.t_end[static_cast<Eigen::Index>(p.kind.size() - 1)] == Approx(out.statistics.execution_time_s));
  // Statistics add up.
  std::int64_t outcomes = 0;
  for (std::int64_t c : out.statistics.outcome_counts) outcomes += c;
  CHECK(outcomes == out.statistics.controllers_simulated);
  // Per mode pair: the columns add up to the totals; every row is a random controller (from ==
  // to) or a transition along an edge of the mode graph.
  const RunStatistics& st = out.statistics;
  REQUIRE(st.mode_pair_outcomes.cols() == static_cast<Eigen::Index>(st.outcome_names.size()));
  REQUIRE(st.mode_pair_outcomes.rows() == static_cast<Eigen::Index>(st.mode_pair_from.size()));
  for (Eigen::Index k = 0; k < st.mode_pair_outcomes.cols(); ++k)
    CHECK(st.mode_pair_outcomes.col(k).cast<std::int64_t>().sum() == st.outcome_counts[static_cast<std::size_t>(k)]);
  for (std::size_t i = 0; i < st.mode_pair_from.size(); ++i)
    CHECK((st.mode_pair_from[i] == st.mode_pair_to[i] ||
           system.graph().adjacent(st.mode_pair_from[i], st.mode_pair_to[i])));
  CHECK(out.statistics.qp_solves == out.statistics.control_steps);
  CHECK(out.statistics.tree_nodes >= static_cast<std::int64_t>(p.kind.size()) + 1);
  CHECK(out.statistics.first_solution_time_s <= out.statistics.planning_time_s + 1e-9);
  CHECK(out.statistics.execution_time_s <=
        out.statistics.first_execution_time_s);  // shortcuts and optimisation only improve
}

// A solved outcome's trajectory passes the verifier.
inline void checkVerifies(const Recorded& out, const control::System& system) {
  ResultFile file = makeResultSkeleton(system.scenario(), system.graph());
  file.trajectory = out.trajectory;
  const verify::Report report = verify::verifyResult(file);
  INFO(verify::formatReport(report));
  CHECK(report.ok());
}

}  // namespace dcgplan::testing
