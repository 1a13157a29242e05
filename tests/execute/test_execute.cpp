// Executing a plan in a world that differs from its scenario: the perturbations' distributions,
// the exact replay of an unperturbed plan, the verifier's last word on every trial, replanning.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "dcgplan/control/sensing.hpp"
#include "dcgplan/control/system.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/execute/execute.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/run/run.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"
#include "temp_dir.hpp"

using namespace dcgplan;

namespace {

std::filesystem::path benchmark(int number) {
  return std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / ("benchmark" + std::to_string(number) + ".yaml");
}

double timeScale() {
  const char* scale = std::getenv("DCGPLAN_TEST_TIME_SCALE");
  return scale != nullptr && std::atof(scale) > 0.0 ? std::atof(scale) : 1.0;
}

// A plan of a scenario as `dcgplan run` writes it, read back from its file (one thread, so that
// the plan is the same on every machine).
ResultFile plannedResult(const std::filesystem::path& scenario, std::uint64_t seed) {
  run::RunChoices choices;
  choices.seed = seed;
  choices.threads = 1;
  choices.time_limit = 60.0 * timeScale();
  const run::Run prepared(loadScenario(scenario), choices);
  run::RunOutcome outcome = prepared.solve({}, "test");
  REQUIRE(outcome.status == planning::PlannerStatus::kSolved);
  TempDir dir;
  writeResultFile(dir.path() / "plan.h5", outcome.result);
  return readResultFile(dir.path() / "plan.h5");
}

// Benchmark 1's plan: a grasp, a hand-over and a placement.
const ResultFile& benchmark1Plan() {
  static const ResultFile plan = plannedResult(benchmark(1), 1);
  return plan;
}

// The test suite's small problem, one arm moving the cube along the table: a grasp and a
// placement, planned in a sixth of benchmark 1's time (the sanitizer builds plan it per test).
const ResultFile& oneArmPlan() {
  static const ResultFile plan =
      plannedResult(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "scenarios" / "one_arm.yaml", 1);
  return plan;
}

// Whether two matrices differ (in size or in any entry).
bool differ(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() != b.rows() || a.cols() != b.cols() || a != b;
}

execute::Options options(int trials) {
  execute::Options o;
  o.trials = trials;
  o.seed = 3;
  o.threads = 2;
  return o;
}

}  // namespace

TEST_CASE("perturbations are named NAME=SIZE, bad ones are refused with the reason") {
  execute::Perturbation p;
  execute::setPerturbation("cube_position=0.02", p);
  execute::setPerturbation("cube_yaw=0.17", p);
  execute::setPerturbation("belt_speed=0.2", p);
  execute::setPerturbation("start_q=0.05", p);
  execute::setPerturbation("sensing=0.001", p);
  CHECK(p == execute::Perturbation{0.02, 0.17, 0.2, 0.05, 0.001});
  CHECK(execute::perturbationText(p) == "cube_position=0.02 cube_yaw=0.17 belt_speed=0.2 start_q=0.05 sensing=0.001");
  CHECK(execute::perturbationText({}) == "none");
  const auto refusal = [](const std::string& assignment) {
    execute::Perturbation q;
    try {
      execute::setPerturbation(assignment, q);
    } catch (const InputError& e) {
      return e.diagnostics().front().message;
    }
    return std::string("accepted");
  };
  CHECK_THAT(refusal("cube_size=0.1"),
             Catch::Contains("unknown perturbation 'cube_size'") && Catch::Contains("cube_position"));
  CHECK_THAT(refusal("cube_yaw=-0.1"), Catch::Contains("must not be negative"));
  CHECK_THAT(refusal("cube_yaw=abc"), Catch::Contains("must be a number"));
  CHECK_THAT(refusal("cube_yaw=0.1x"), Catch::Contains("must be a number"));
  CHECK_THAT(refusal("cube_yaw=nan"), Catch::Contains("must be a number"));
  CHECK_THAT(refusal("cube_yaw"), Catch::Contains("expected NAME=SIZE"));
}

TEST_CASE("each perturbation is drawn from its documented distribution, reproducibly") {
  const execute::Perturbation p{0.02, 0.17, 0.2, 0.05, 0.001};
  std::mt19937_64 rng(11), again(11);
  constexpr int kDraws = 20000;
  double radius_squared = 0.0, yaw = 0.0, belt = 0.0, q_squared = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const execute::Draw d = execute::drawPerturbation(p, 14, rng);
    const execute::Draw e = execute::drawPerturbation(p, 14, again);
    REQUIRE(d.cube_offset == e.cube_offset);
    REQUIRE(d.start_offset == e.start_offset);
    REQUIRE(d.sensing_seed == e.sensing_seed);
    REQUIRE(d.cube_offset.norm() <= 0.02);
    REQUIRE(std::abs(d.cube_yaw) <= 0.17);
    REQUIRE(std::abs(d.belt_factor - 1.0) <= 0.2);
    REQUIRE(d.start_offset.size() == 14);
    REQUIRE(d.start_offset.cwiseAbs().maxCoeff() <= 0.05);
    radius_squared += d.cube_offset.squaredNorm();
    yaw += d.cube_yaw;
    belt += d.belt_factor;
    q_squared += d.start_offset.squaredNorm() / 14;
  }
  // Uniform over the disc: E[r^2] = R^2 / 2 (a uniform radius would give R^2 / 3).
  CHECK(radius_squared / kDraws == Approx(0.02 * 0.02 / 2).epsilon(0.03));
  CHECK(std::abs(yaw / kDraws) < 0.005);
  CHECK(belt / kDraws == Approx(1.0).margin(0.005));
  CHECK(q_squared / kDraws == Approx(0.05 * 0.05 / 3).epsilon(0.03));  // uniform in [-A, A]: A^2 / 3

  std::mt19937_64 exact(5);
  const execute::Draw none = execute::drawPerturbation({}, 14, exact);
  CHECK(none.cube_offset.isZero());
  CHECK(none.cube_yaw == 0.0);
  CHECK(none.belt_factor == 1.0);
  CHECK(none.start_offset.isZero());
}

TEST_CASE(
    "the true world moves the cube in its support's plane, turns it about the normal, scales belts and clamps starts") {
  const Scenario planned = loadScenario(benchmark(5));
  execute::Draw draw;
  draw.cube_offset = {0.015, -0.01};
  draw.cube_yaw = 0.1;
  draw.belt_factor = 1.15;
  draw.start_offset = Eigen::VectorXd::Constant(14, 0.05);
  draw.start_offset[3] = 10.0;  // far outside the limits: clamped
  const Scenario truth = execute::trueWorld(planned, draw);
  const Pose before = planned.object.start_pose, after = truth.object.start_pose;
  const SurfaceSpec& support = *planned.findSurface(planned.object.start_support);
  const Eigen::Vector3d moved = support.pose.linear().transpose() * (after.translation() - before.translation());
  CHECK(moved.x() == Approx(0.015));
  CHECK(moved.y() == Approx(-0.01));
  CHECK(moved.z() == Approx(0.0).margin(1e-12));  // still resting on its support
  const Eigen::AngleAxisd turn(after.linear() * before.linear().transpose());
  CHECK(turn.angle() == Approx(0.1));
  CHECK(std::abs(turn.axis().dot(support.pose.linear().col(2))) == Approx(1.0));
  for (std::size_t s = 0; s < planned.surfaces.size(); ++s)
    CHECK(truth.surfaces[s].velocity.isApprox(1.15 * planned.surfaces[s].velocity));
  CHECK(truth.robots[0].start[3] == truth.robots[0].position_upper[3]);
  CHECK(truth.robots[0].start[0] == Approx(planned.robots[0].start[0] + 0.05));
  CHECK(truth.robots[1].start[3] == Approx(planned.robots[1].start[3] + 0.05));
}

TEST_CASE("without differences the closed loop reproduces the plan bit for bit, and open loop succeeds") {
  const ResultFile& plan = benchmark1Plan();
  for (const execute::Mode mode : {execute::Mode::kClosedLoop, execute::Mode::kOpenLoop}) {
    execute::Options o = options(3);
    o.mode = mode;
    o.keep_results = true;
    const execute::Execution execution(plan, o);
    const execute::Report report = execution.run();
    CHECK(report.summary.succeeded == 3);
    for (const execute::Trial& trial : report.trials) {
      REQUIRE(trial.result);
      const TrajectoryData& a = plan.trajectory;
      const TrajectoryData& b = trial.result->trajectory;
      REQUIRE(b.size() == a.size());
      CHECK(b.t == a.t);
      CHECK(b.q == a.q);
      CHECK(b.qd == a.qd);
      CHECK(b.u == a.u);
      CHECK(b.mode == a.mode);
      // Open loop recomputes the cube from the arm's kinematics: equal to rounding.
      if (mode == execute::Mode::kClosedLoop)
        CHECK(b.object_pose == a.object_pose);
      else
        CHECK(b.object_pose.isApprox(a.object_pose, 1e-9));
      CHECK(trial.result->execution->outcome == "succeeded");
      CHECK(verify::verifyResult(*trial.result).ok());
    }
  }
}

TEST_CASE("trials are reproducible whatever the threads, and every success passes verify") {
  execute::Options o = options(8);
  o.perturbation = {0.02, 0.17, 0.0, 0.05, 0.0};
  o.keep_results = true;
  o.threads = 1;
  const execute::Execution one(oneArmPlan(), o);
  const execute::Report serial = one.run();
  o.threads = 2;
  const execute::Execution two(oneArmPlan(), o);
  const execute::Report parallel = two.run();
  REQUIRE(serial.trials.size() == 8);
  for (std::size_t i = 0; i < serial.trials.size(); ++i) {
    const execute::Trial& a = serial.trials[i];
    const execute::Trial& b = parallel.trials[i];
    CHECK(a.draw.cube_offset == b.draw.cube_offset);
    CHECK(a.draw.start_offset == b.draw.start_offset);
    CHECK(a.succeeded == b.succeeded);
    CHECK_FALSE(differ(a.result->trajectory.q, b.result->trajectory.q));
    const execute::Trial alone = two.runTrial(static_cast<int>(i));
    CHECK(alone.draw.cube_yaw == a.draw.cube_yaw);
    if (a.succeeded) CHECK(verify::verifyResult(*a.result).ok());
    // The true world is the trial's /world: the cube starts where it was drawn.
    const Pose start = fromPoseVector(a.result->world.object_start_pose);
    CHECK((start.translation() - fromPoseVector(oneArmPlan().world.object_start_pose).translation()).norm() ==
          Approx(a.draw.cube_offset.norm()).margin(1e-12));
    CHECK(a.result->execution->perturbation == "cube_position=0.02 cube_yaw=0.17 start_q=0.05");
  }
  CHECK(serial.summary.succeeded == parallel.summary.succeeded);
  CHECK(serial.summary.succeeded >= 7);  // the closed loop follows the cube
}

TEST_CASE("open loop misses a displaced cube: the failure is counted with its cause") {
  execute::Options o = options(5);
  o.mode = execute::Mode::kOpenLoop;
  o.perturbation.cube_position = 0.02;
  const execute::Report report = execute::Execution(oneArmPlan(), o).run();
  CHECK(report.summary.succeeded == 0);
  CHECK(report.summary.failures.at("missed_grasp") == 5);
  CHECK(report.summary.success_rate == 0.0);
}

TEST_CASE("a trial the verifier refuses is never counted as a success") {
  execute::Options o = options(4);
  o.perturbation.cube_yaw = 0.1;
  o.keep_results = true;
  // The fault: joint A/joint_2 is pushed beyond its limit for one sample in the middle.
  o.inject_fault = [](ResultFile& file) {
    const Eigen::Index middle = file.trajectory.q.rows() / 2;
    file.trajectory.q(middle, 1) = file.world.robots[0].position_upper[1] + 0.1;
  };
  const execute::Report report = execute::Execution(oneArmPlan(), o).run();
  CHECK(report.summary.succeeded == 0);
  CHECK(report.summary.failures.at("position_limit") == 4);
  for (const execute::Trial& t : report.trials) {
    CHECK_FALSE(t.succeeded);
    CHECK(t.result->result.status == "failed");
    CHECK(t.result->execution->outcome == "position_limit");
  }
}

TEST_CASE("a plan that leaves the goal unreached is planned again from the true state and succeeds") {
  ResultFile plan = oneArmPlan();
  // Execution stops before the last controller (the placement in the goal): the cube is still held.
  const std::size_t K = plan.plan.kind.size() - 1;
  plan.plan.kind.resize(K);
  plan.plan.from_mode.resize(K);
  plan.plan.to_mode.resize(K);
  plan.plan.t_start.conservativeResize(static_cast<Eigen::Index>(K));
  plan.plan.t_end.conservativeResize(static_cast<Eigen::Index>(K));
  plan.plan.duration.conservativeResize(static_cast<Eigen::Index>(K));
  plan.plan.target_q.conservativeResize(static_cast<Eigen::Index>(K), Eigen::NoChange);

  execute::Options o = options(2);
  o.perturbation.cube_position = 0.01;
  const execute::Report without = execute::Execution(plan, o).run();
  CHECK(without.summary.succeeded == 0);
  CHECK(without.summary.failures.at("missed_goal") == 2);

  o.replan = true;
  o.replan_time_limit = 5.0 * timeScale();
  o.keep_results = true;
  const execute::Report with = execute::Execution(plan, o).run();
  CHECK(with.summary.succeeded == 2);
  CHECK(with.summary.replans == 2);
  for (const execute::Trial& t : with.trials) {
    CHECK(t.replans == 1);
    REQUIRE(t.result);
    CHECK(t.result->execution->replans == 1);
    const verify::Report check = verify::verifyResult(*t.result);
    INFO(verify::formatReport(check));
    CHECK(check.ok());
    // The arms braked to rest and waited for the replan's time limit before the new plan began.
    CHECK(t.execution_time_s > plan.plan.t_end[static_cast<Eigen::Index>(K) - 1] + o.replan_time_limit);
  }
}

TEST_CASE("bad executions are refused before any trial") {
  const auto refusal = [](ResultFile plan, execute::Options o) {
    try {
      const execute::Execution execution(std::move(plan), std::move(o));
    } catch (const InputError& e) {
      return e.diagnostics().front().message;
    }
    return std::string("accepted");
  };
  ResultFile no_plan = oneArmPlan();
  no_plan.plan = PlanData{};
  no_plan.trajectory.resize(0, static_cast<Eigen::Index>(no_plan.trajectory.joint_names.size()));
  no_plan.result.status = "time_limit";
  CHECK_THAT(refusal(no_plan, options(1)), Catch::Contains("no plan to execute"));
  CHECK_THAT(refusal(oneArmPlan(), options(0)), Catch::Contains("at least 1"));
  execute::Options open_replan = options(1);
  open_replan.mode = execute::Mode::kOpenLoop;
  open_replan.replan = true;
  CHECK_THAT(refusal(oneArmPlan(), open_replan), Catch::Contains("closed loop"));
  ResultFile no_scenario = oneArmPlan();
  no_scenario.info.scenario_file.clear();
  CHECK_THAT(refusal(no_scenario, options(1)), Catch::Contains("does not say where its scenario was"));
}

TEST_CASE("sensing noise moves what the controllers see, not the cube, and is reproducible") {
  execute::Options o = options(2);
  o.perturbation.sensing = 0.0005;
  o.keep_results = true;
  const execute::Execution execution(oneArmPlan(), o);
  const execute::Trial a = execution.runTrial(0), b = execution.runTrial(0), c = execution.runTrial(1);
  REQUIRE(a.result);
  CHECK_FALSE(differ(a.result->trajectory.q, b.result->trajectory.q));  // the same noise for the same trial
  CHECK(differ(a.result->trajectory.q, c.result->trajectory.q));        // another trial, other noise
  CHECK(differ(a.result->trajectory.q, oneArmPlan().trajectory.q));     // the arm reacts to what it sees
  // The true cube rests where the scenario put it until it is grasped.
  CHECK(a.result->trajectory.object_pose.row(1) == oneArmPlan().trajectory.object_pose.row(1));
}

TEST_CASE(
    "sensing noise: the estimate's error has the filter's standard deviation, zero mean, and repeats with its seed") {
  constexpr double kSigma = 0.002, kGain = 0.05;
  control::SensingNoise noise(kSigma, 42, kGain), same(kSigma, 42, kGain), raw(kSigma, 7, 1.0);
  const Eigen::Vector3d first = noise.next();
  CHECK(first == same.next());
  CHECK(first.norm() > 0.0);
  constexpr int kSteps = 200000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), squares = Eigen::Vector3d::Zero(),
                  raw_squares = Eigen::Vector3d::Zero();
  for (int i = 0; i < kSteps; ++i) {
    const Eigen::Vector3d e = noise.next();
    REQUIRE(e == same.next());
    sum += e;
    squares += e.cwiseAbs2();
    raw_squares += raw.next().cwiseAbs2();
  }
  const double expected = kSigma * std::sqrt(kGain / (2.0 - kGain));  // 0.16 sigma
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(std::abs(sum[axis] / kSteps) < 0.1 * expected);  // filtered samples are correlated: a loose bound
    CHECK(std::sqrt(squares[axis] / kSteps) == Approx(expected).epsilon(0.05));
    CHECK(std::sqrt(raw_squares[axis] / kSteps) == Approx(kSigma).epsilon(0.02));
  }
  CHECK_FALSE(control::SensingNoise().active());
}

TEST_CASE("a draw that leaves the cube off its support is drawn again, and counted") {
  execute::Options o = options(6);
  o.perturbation.cube_position = 0.8;  // the table's edge is 0.25 m from the cube's start in x
  o.keep_results = true;
  const execute::Report report = execute::Execution(oneArmPlan(), o).run();
  CHECK(report.summary.redraws > 0);
  int redraws = 0;
  const SurfaceSpec table =
      *loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "scenarios" / "one_arm.yaml")
           .findSurface("table");
  for (const execute::Trial& t : report.trials) {
    redraws += t.draw.redraws;
    REQUIRE(t.result);
    CHECK(t.result->execution->redraws == t.draw.redraws);
    CHECK(table.isOver(fromPoseVector(t.result->world.object_start_pose).translation()));
  }
  CHECK(redraws == report.summary.redraws);

  execute::Options nowhere = options(2);
  nowhere.perturbation.cube_position = 100.0;  // never on the table
  const execute::Report none = execute::Execution(oneArmPlan(), nowhere).run();
  CHECK(none.summary.succeeded == 0);
  CHECK(none.summary.failures.at("no_valid_draw") == 2);
}

TEST_CASE("the goal margin shrinks the goal region along x and y, at most by a quarter, never in height") {
  const Scenario scenario = loadScenario(benchmark(1));  // goal x, y in [0.50, 0.60], z in [0, 0.10]
  const control::System system(scenario);
  CHECK(system.inGoalRegion({0.51, 0.55, 0.03}));
  CHECK_FALSE(system.inGoalRegion({0.51, 0.55, 0.03}, 0.02));
  CHECK(system.inGoalRegion({0.53, 0.57, 0.03}, 0.02));
  CHECK_FALSE(system.inGoalRegion({0.55, 0.59, 0.03}, 0.02));
  CHECK(system.inGoalRegion({0.55, 0.55, 0.005}, 0.02));  // a small cube's height is not shrunk away
  CHECK(system.inGoalRegion({0.526, 0.55, 0.03}, 1.0));   // at most a quarter of the 0.10 m
  CHECK_FALSE(system.inGoalRegion({0.524, 0.55, 0.03}, 1.0));
}
