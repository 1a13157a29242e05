// QP solve times on controller-shaped problems (docs/planner.md, "Controllers").
//
// x = [u (14 joint accelerations); ε (6 slacks)], H = diag(W, ρ W_ε), constant per controller.
// 40 rows: 6 target-mode equalities with slack columns (J_t u − ε = rhs, a grasp being approached),
// 4 current-mode equalities without slack (the other arm holding its pose), 30 collision-style
// one-sided rows (J_c u ≤ rhs). Bounds on every variable: joint acceleration limits merged with the
// velocity limits over one period, and a box on the slacks.
//
// The problem drifts smoothly along a closed path of control steps (Jacobians rotate, right-hand
// sides and the reference acceleration move), as consecutive control steps do; the warm benchmark
// starts each step from the previous step's active set.

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "dcgplan/qp/solver.hpp"

namespace {

using dcgplan::qp::ActiveSide;
using dcgplan::qp::Result;
using dcgplan::qp::Solver;
using dcgplan::qp::Status;

constexpr int kJoints = 14;
constexpr int kSlacks = 6;
constexpr int kVariables = kJoints + kSlacks;
constexpr int kTargetRows = 6;
constexpr int kHoldRows = 4;
constexpr int kCollisionRows = 30;
constexpr int kRows = kTargetRows + kHoldRows + kCollisionRows;
constexpr int kSteps = 200;  // one closed loop of control steps
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Step {
  Eigen::VectorXd c, lb, ub, lA, uA;
  Eigen::MatrixXd A;
};

struct Family {
  Eigen::MatrixXd H;
  std::vector<Step> steps;
};

Family makeFamily() {
  std::mt19937_64 rng(2019);
  std::normal_distribution<double> normal;
  auto gaussian = [&](int rows, int cols) {
    Eigen::MatrixXd M(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
    return M;
  };

  Family family;
  Eigen::VectorXd weights(kVariables);
  for (int i = 0; i < kJoints; ++i) weights[i] = 1.0 + 0.1 * i;  // heavier proximal joints
  weights.tail(kSlacks).setConstant(1e5);                        // slack ≫ motion
  family.H = weights.asDiagonal();

  // Jacobian-like rows: a base matrix and two drift directions, combined along the loop.
  const Eigen::MatrixXd target0 = gaussian(kTargetRows, 7), target1 = gaussian(kTargetRows, 7);
  const Eigen::MatrixXd hold0 = gaussian(kHoldRows, 7), hold1 = gaussian(kHoldRows, 7);
  const Eigen::MatrixXd collision0 = gaussian(kCollisionRows, kJoints);
  const Eigen::MatrixXd collision1 = gaussian(kCollisionRows, kJoints);
  // Collision pairs involve one arm or both: zero the joints a pair does not depend on.
  Eigen::MatrixXd collisionMask = Eigen::MatrixXd::Ones(kCollisionRows, kJoints);
  for (int r = 0; r < kCollisionRows; ++r) {
    if (r % 3 == 0) collisionMask.block(r, 7, 1, 7).setZero();  // arm A against the world
    if (r % 3 == 1) collisionMask.block(r, 0, 1, 7).setZero();  // arm B against the world
    const int links = 2 + r % 5;                                // nearer the base: fewer joints
    for (int j = links; j < 7; ++j) collisionMask(r, j) = collisionMask(r, 7 + j) = 0.0;
  }
  const Eigen::VectorXd targetRhs = 2.0 * gaussian(kTargetRows, 1);
  const Eigen::VectorXd holdRhs = gaussian(kHoldRows, 1);
  // −Kp g − Kd ġ: most pairs are far apart (loose rows), a few are close (rows that bind).
  Eigen::VectorXd collisionRhs = gaussian(kCollisionRows, 1).cwiseAbs();
  for (int r = 0; r < kCollisionRows; ++r)
    collisionRhs[r] = r % 10 < 3 ? 0.5 + 2.0 * collisionRhs[r] : 30.0 + 30.0 * collisionRhs[r];
  const Eigen::VectorXd reference0 = 8.0 * gaussian(kJoints, 1);
  const Eigen::VectorXd reference1 = 4.0 * gaussian(kJoints, 1);
  const Eigen::VectorXd velocity0 = 1.3 * gaussian(kJoints, 1).array().tanh();  // |q̇| < 1.3

  for (int k = 0; k < kSteps; ++k) {
    const double phase = 2.0 * M_PI * k / kSteps;
    const double a = 0.15 * std::sin(phase), b = 0.15 * std::cos(phase);
    Step step;
    step.A.setZero(kRows, kVariables);
    step.A.block(0, 0, kTargetRows, 7) = target0 + a * target1;
    step.A.block(0, kJoints, kTargetRows, kSlacks) = -Eigen::MatrixXd::Identity(kTargetRows, kSlacks);
    step.A.block(kTargetRows, 7, kHoldRows, 7) = hold0 + b * hold1;
    step.A.block(kTargetRows + kHoldRows, 0, kCollisionRows, kJoints) =
        (collision0 + a * collision1).cwiseProduct(collisionMask);
    step.lA.resize(kRows);
    step.uA.resize(kRows);
    step.lA.head(kTargetRows) = step.uA.head(kTargetRows) = targetRhs * (1.0 + b);
    step.lA.segment(kTargetRows, kHoldRows) = step.uA.segment(kTargetRows, kHoldRows) = holdRhs * a;
    step.lA.tail(kCollisionRows).setConstant(-kInf);
    step.uA.tail(kCollisionRows) = collisionRhs * (1.0 + a);

    // u_ref from a PD pull; bounds: |u| ≤ 20 and |q̇ + u dt| ≤ 1.5 with dt = 10 ms.
    const Eigen::VectorXd reference = reference0 + std::sin(2 * phase) * reference1;
    step.c = Eigen::VectorXd::Zero(kVariables);
    step.c.head(kJoints) = -weights.head(kJoints).cwiseProduct(reference);
    const Eigen::VectorXd velocity = velocity0 * (1.0 - 0.1 * a);
    step.lb.resize(kVariables);
    step.ub.resize(kVariables);
    for (int i = 0; i < kJoints; ++i) {
      step.lb[i] = std::max(-20.0, (-1.5 - velocity[i]) / 0.01);
      step.ub[i] = std::min(20.0, (1.5 - velocity[i]) / 0.01);
    }
    step.lb.tail(kSlacks).setConstant(-1e3);
    step.ub.tail(kSlacks).setConstant(1e3);
    family.steps.push_back(std::move(step));
  }
  return family;
}

const Family& family() {
  static const Family instance = makeFamily();
  return instance;
}

Status solveStep(Solver& solver, const Step& s, Result& result, std::span<const ActiveSide> warm) {
  return solver.solve(s.c, s.A, s.lA, s.uA, s.lb, s.ub, result, warm);
}

int activeCount(const Result& result) {
  int count = 0;
  for (ActiveSide side : result.activeSet()) count += side != ActiveSide::kInactive;
  return count;
}

void BM_QpColdSolve(benchmark::State& state) {
  const Family& f = family();
  Solver solver(kVariables, kRows);
  solver.setHessian(f.H);
  Result result;
  long iterations = 0, active = 0, solves = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const Status status = solveStep(solver, f.steps[k], result, {});
    if (status != Status::kOptimal) {
      state.SkipWithError("a step is not solved to optimality");
      break;
    }
    iterations += result.iterations();
    active += activeCount(result);
    ++solves;
    k = (k + 1) % f.steps.size();
  }
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(std::max(solves, 1L));
  state.counters["active"] = static_cast<double>(active) / static_cast<double>(std::max(solves, 1L));
}
BENCHMARK(BM_QpColdSolve);

void BM_QpWarmSolve(benchmark::State& state) {
  const Family& f = family();
  Solver solver(kVariables, kRows);
  solver.setHessian(f.H);
  Result result;
  solveStep(solver, f.steps.back(), result, {});
  std::vector<ActiveSide> previous = result.activeSet();
  long iterations = 0, solves = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const Status status = solveStep(solver, f.steps[k], result, previous);
    if (status != Status::kOptimal) {
      state.SkipWithError("a step is not solved to optimality");
      break;
    }
    std::copy(result.activeSet().begin(), result.activeSet().end(), previous.begin());
    iterations += result.iterations();
    ++solves;
    k = (k + 1) % f.steps.size();
  }
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(std::max(solves, 1L));
}
BENCHMARK(BM_QpWarmSolve);

// A new controller (or changed weights) pays for one Hessian factorisation.
void BM_QpSetHessian(benchmark::State& state) {
  const Family& f = family();
  Solver solver(kVariables, kRows);
  for (auto _ : state) benchmark::DoNotOptimize(solver.setHessian(f.H));
}
BENCHMARK(BM_QpSetHessian);

}  // namespace

BENCHMARK_MAIN();
