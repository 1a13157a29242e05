// Control steps (FK, distances, QP, integration) of three typical controllers: a grasp from the
// table and a carry with the cube held in benchmark 3 (two walls), and a hand-over in benchmark 1
// (in benchmark 3 a hand-over needs a side grasp through the window). Reported per control step,
// with the time split into kinematics, distances and QP. The argument is controller.torque_limits
// (1: the default, the torque rows in every step; 0: without them), for the cost of those rows.
// With the robot descriptions at hand, the same hand-over by two Franka Pandas (links as convex
// hulls of meshes) in benchmark 1's world (tests/data/generality/two_pandas.yaml).
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;
using namespace dcgplan::control;

namespace {

struct Fixture {
  Fixture(const std::string& file, Eigen::Vector3d carry_to, bool torque_limits)
      : scenario(withTorqueLimits(loadScenario(std::string(DCGPLAN_SOURCE_DIR) + "/" + file), torque_limits)) {
    grasped =
        simulateController(system, worker, start, Controller::transition(system.graph().find("A", 4))).final_state;
    const RobotSystem& a = system.robot(0);
    kinematics::KinematicData data(*a.model);
    Eigen::VectorXd joints = grasped.q.segment(a.offset, a.nq);
    solveIk(a, data, IkTarget{carry_to, -Eigen::Vector3d::UnitZ()}, joints);
    carry_target = grasped.q;
    carry_target.segment(a.offset, a.nq) = joints;
    carried = simulateController(system, worker, grasped, Controller::random(carry_target)).final_state;
  }

  static Scenario withTorqueLimits(Scenario s, bool on) {
    s.controller.torque_limits = on;
    return s;
  }

  Scenario scenario;
  System system{scenario};
  Worker worker{system};
  State start = startState(system);
  State grasped, carried;
  Eigen::VectorXd carry_target;
};

Fixture& walls(bool torque_limits) {
  static Fixture with("scenarios/benchmark3.yaml", {-0.2, 0.4, 0.3}, true),
      without("scenarios/benchmark3.yaml", {-0.2, 0.4, 0.3}, false);
  return torque_limits ? with : without;
}
Fixture& open(bool torque_limits) {
  static Fixture with("scenarios/benchmark1.yaml", {0.0, 0.4, 0.45}, true),
      without("scenarios/benchmark1.yaml", {0.0, 0.4, 0.45}, false);
  return torque_limits ? with : without;
}
#ifdef DCGPLAN_ROBOTS_DIR
Fixture& pandas(bool torque_limits) {
  setenv("ROS_PACKAGE_PATH", DCGPLAN_ROBOTS_DIR, 0);  // for package://example-robot-data/...
  static Fixture with("tests/data/generality/two_pandas.yaml", {0.0, 0.4, 0.45}, true),
      without("tests/data/generality/two_pandas.yaml", {0.0, 0.4, 0.45}, false);
  return torque_limits ? with : without;
}
#endif

void report(benchmark::State& state, const SimulationStatistics& total) {
  const double steps = static_cast<double>(total.control_steps);
  state.counters["steps"] = benchmark::Counter(steps);
  state.counters["kinematics_us"] = benchmark::Counter(1e6 * total.kinematics_time_s / steps);
  state.counters["distances_us"] = benchmark::Counter(1e6 * total.distance_time_s / steps);
  state.counters["qp_us"] = benchmark::Counter(1e6 * total.qp_time_s / steps);
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
}

void run(benchmark::State& state, Fixture& f, const State& from, const Controller& controller) {
  SimulationStatistics total;
  for (auto _ : state) {
    const SimulationResult r = simulateController(f.system, f.worker, from, controller, false);
    total.control_steps += r.statistics.control_steps;
    total.kinematics_time_s += r.statistics.kinematics_time_s;
    total.distance_time_s += r.statistics.distance_time_s;
    total.qp_time_s += r.statistics.qp_time_s;
    benchmark::DoNotOptimize(r.final_state.q.data());
  }
  report(state, total);
}

void BM_GraspFromTable_Benchmark3(benchmark::State& state) {
  Fixture& f = walls(state.range(0) != 0);
  run(state, f, f.start, Controller::transition(f.system.graph().find("A", 4)));
}
void BM_CarryHeldCube_Benchmark3(benchmark::State& state) {
  Fixture& f = walls(state.range(0) != 0);
  run(state, f, f.grasped, Controller::random(f.carry_target));
}
void BM_HandOver_Benchmark1(benchmark::State& state) {
  Fixture& f = open(state.range(0) != 0);
  run(state, f, f.carried, Controller::transition(f.system.graph().find("B", 5)));
}
#ifdef DCGPLAN_ROBOTS_DIR
void BM_HandOver_TwoPandas(benchmark::State& state) {
  Fixture& f = pandas(state.range(0) != 0);
  run(state, f, f.carried, Controller::transition(f.system.graph().find("B", 5)));
}
#endif

}  // namespace

BENCHMARK(BM_GraspFromTable_Benchmark3)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CarryHeldCube_Benchmark3)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HandOver_Benchmark1)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
#ifdef DCGPLAN_ROBOTS_DIR
BENCHMARK(BM_HandOver_TwoPandas)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
#endif
BENCHMARK_MAIN();
