// Signed distances of one control step in the benchmark-3 world (two arms with grippers, cube,
// two walls, table and belt slabs) at the home configuration, activation distance 0.10 m.

#include <benchmark/benchmark.h>

#include "../geometry/scene_fixture.hpp"
#include "arm_urdf.hpp"
#include "dcgplan/geometry/kept_apart.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;

namespace {

// Leaves out the pairs of each arm that its joint limits keep 1 cm apart, as the planner does.
std::shared_ptr<SceneDescription> withoutKeptApart(testing::Benchmark3World& world) {
  CollisionScene proof_scene(world.description);
  for (const RobotBodies* robot : {&world.a, &world.b})
    for (const KeptApartPair& kept : pairsKeptApartByLimits(proof_scene, *robot, world.arm, 0.01))
      world.description->acm().exclude(kept.pair.a, kept.pair.b, Exclusion::kKeptApart);
  return world.description;
}

struct Setup {
  explicit Setup(bool skip_kept_apart = false) : scene(skip_kept_apart ? withoutKeptApart(world) : world.description) {
    pose();
  }
  testing::Benchmark3World world{test::kArmUrdf};
  CollisionScene scene;
  kinematics::KinematicData data_a{world.arm}, data_b{world.arm};
  std::vector<PairDistance> out = std::vector<PairDistance>(scene.maxPairs());
  std::vector<BodyPair> resting{{world.cube, world.table}};

  void pose() {
    const Eigen::VectorXd home = Eigen::VectorXd::Zero(world.arm.nq());
    kinematics::forwardKinematics(world.arm, data_a, home, world.base_a);
    kinematics::forwardKinematics(world.arm, data_b, home, world.base_b);
  }
  // Everything the geometry does in one step: pose all moving bodies, all distances.
  std::size_t step() {
    setRobotPoses(scene, world.a, data_a);
    setRobotPoses(scene, world.b, data_b);
    scene.setPose(world.cube, world.cubeStart());
    return scene.computeDistances({0.10, resting}, out);
  }
};

// One step's distances, with the counts of the pairs they went through.
void runStep(benchmark::State& state, bool skip_kept_apart) {
  Setup s(skip_kept_apart);
  std::size_t pairs = 0;
  for (auto _ : state) {
    pairs = s.step();
    benchmark::DoNotOptimize(s.out.data());
  }
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["narrow_phase"] = static_cast<double>(s.scene.lastNarrowPhaseCount());
  state.counters["candidates"] = static_cast<double>(s.scene.maxPairs());
}

void BM_Benchmark3HomeAllDistances(benchmark::State& state) { runStep(state, false); }
BENCHMARK(BM_Benchmark3HomeAllDistances);

// The same with the pairs the joint limits keep apart left out (the planner's default).
void BM_Benchmark3HomeWithoutKeptApart(benchmark::State& state) { runStep(state, true); }
BENCHMARK(BM_Benchmark3HomeWithoutKeptApart);

// The proof itself, for one arm (done once per URDF before planning).
void BM_KeptApartProofOneArm(benchmark::State& state) {
  testing::Benchmark3World world{test::kArmUrdf};
  CollisionScene scene(world.description);
  std::size_t kept = 0;
  for (auto _ : state) kept = pairsKeptApartByLimits(scene, world.a, world.arm, 0.01).size();
  state.counters["kept_apart"] = static_cast<double>(kept);
}
BENCHMARK(BM_KeptApartProofOneArm)->Unit(benchmark::kMillisecond);

// The same without the broad phase: narrow phase on every candidate pair.
void BM_Benchmark3HomeBruteForce(benchmark::State& state) {
  Setup s;
  s.step();
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.scene.computeDistancesBruteForce({0.10, s.resting}, s.out));
  }
}
BENCHMARK(BM_Benchmark3HomeBruteForce);

void BM_BoxBoxSeparated(benchmark::State& state) {
  ConvexShape a(Box{Eigen::Vector3d(0.1, 0.2, 0.3)}), b(Box{Eigen::Vector3d(0.4, 0.3, 0.2)});
  DistanceSolver solver;
  Pose pa = Pose::Identity();
  pa.translation() = Eigen::Vector3d(0.4, 0.1, 0.05);
  pa.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (auto _ : state) benchmark::DoNotOptimize(solver.compute(a, pa, b, Pose::Identity()));
}
BENCHMARK(BM_BoxBoxSeparated);

void BM_CylinderCylinderSeparated(benchmark::State& state) {
  ConvexShape a(Cylinder{0.06, 0.2}), b(Cylinder{0.065, 0.2});
  DistanceSolver solver;
  Pose pa = Pose::Identity();
  pa.translation() = Eigen::Vector3d(0.15, 0.05, 0.3);
  pa.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto _ : state) benchmark::DoNotOptimize(solver.compute(a, pa, b, Pose::Identity()));
}
BENCHMARK(BM_CylinderCylinderSeparated);

void BM_BoxBoxPenetrating(benchmark::State& state) {
  ConvexShape a(Box{Eigen::Vector3d(0.1, 0.2, 0.3)}), b(Box{Eigen::Vector3d(0.4, 0.3, 0.2)});
  DistanceSolver solver;
  Pose pa = Pose::Identity();
  pa.translation() = Eigen::Vector3d(0.2, 0.05, 0.05);
  pa.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (auto _ : state) benchmark::DoNotOptimize(solver.compute(a, pa, b, Pose::Identity()));
}
BENCHMARK(BM_BoxBoxPenetrating);

}  // namespace

BENCHMARK_MAIN();
