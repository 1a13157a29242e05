// Kinematics per control step for one 7-DOF arm (our iiwa 14 + gripper URDF): forward kinematics of
// all links with velocities, the tool point Jacobian and its bias acceleration J̇q̇; the mass matrix
// and the bias torques of the torque rows.
#include <benchmark/benchmark.h>

#include <random>

#include "arm_urdf.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/dynamics.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace {

using namespace dcgplan;
using namespace dcgplan::kinematics;

const KinematicModel& arm() {
  static const KinematicModel model = KinematicModel::fromUrdfFile(::dcgplan::test::kArmUrdf);
  return model;
}

// A few seeded configurations, cycled so the branch predictor and sin/cos see varied inputs.
struct Inputs {
  std::vector<Eigen::VectorXd> q, qd;
  explicit Inputs(const KinematicModel& model) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 64; ++i) {
      q.push_back(Eigen::VectorXd::NullaryExpr(model.nq(), [&] { return 2.0 * u(rng); }));
      qd.push_back(Eigen::VectorXd::NullaryExpr(model.nq(), [&] { return u(rng); }));
    }
  }
};

Pose basePose() {
  Pose base = Pose::Identity();
  base.translation() = Eigen::Vector3d(-0.55, 0, 0);
  return base;
}

// The control-step workload: FK of all links + velocities, tool Jacobian, tool J̇q̇.
void BM_FkJacobianBias(benchmark::State& state) {
  const KinematicModel& model = arm();
  const Inputs in(model);
  KinematicData data(model);
  Matrix6Xd J(6, model.nq());
  const int tool = model.linkIndex("tool");
  const Pose base = basePose();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 63;
    forwardKinematics(model, data, in.q[k], in.qd[k], base);
    pointJacobian(model, data, tool, Eigen::Vector3d::Zero(), PointFrame::kLink, J);
    Vector6d bias = pointBiasAcceleration(model, data, tool, Eigen::Vector3d::Zero(), PointFrame::kLink);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(bias);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FkJacobianBias);

void BM_ForwardKinematicsPoses(benchmark::State& state) {
  const KinematicModel& model = arm();
  const Inputs in(model);
  KinematicData data(model);
  const Pose base = basePose();
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(model, data, in.q[i++ & 63], base);
    benchmark::DoNotOptimize(data.link_pose.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematicsPoses);

void BM_PointJacobian(benchmark::State& state) {
  const KinematicModel& model = arm();
  KinematicData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Constant(model.nq(), 0.3), basePose());
  Matrix6Xd J(6, model.nq());
  const int tool = model.linkIndex("tool");
  for (auto _ : state) {
    pointJacobian(model, data, tool, Eigen::Vector3d(0, 0, 0.01), PointFrame::kLink, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PointJacobian);

// The torque rows' dynamics per robot and step: M(q) and h(q, q̇), a held cube on the tool.
void BM_MassMatrixAndBiasTorques(benchmark::State& state) {
  const KinematicModel& model = arm();
  const Inputs in(model);
  KinematicData data(model);
  DynamicsData dynamics(model);
  const Pose base = basePose();
  const Payload cube =
      heldPayload(model.linkIndex("tool"), 0.2, boxInertia(0.2, Eigen::Vector3d::Constant(0.06)), Pose::Identity());
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 63;
    forwardKinematics(model, data, in.q[k], in.qd[k], base);
    massMatrix(model, data, dynamics, &cube);
    biasTorques(model, data, dynamics, kStandardGravity, &cube);
    benchmark::DoNotOptimize(dynamics.mass_matrix.data());
    benchmark::DoNotOptimize(dynamics.tau.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MassMatrixAndBiasTorques);

}  // namespace

BENCHMARK_MAIN();
