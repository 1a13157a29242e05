#pragma once
// Random QP generators and helpers shared by the QP tests. Every generator takes the RNG it draws
// from, so a test case is reproduced from its seed alone.

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <span>

#include "dcgplan/qp/kkt.hpp"
#include "dcgplan/qp/solver.hpp"

namespace dcgplan::qp::test {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Problem {
  Eigen::MatrixXd H;
  Eigen::VectorXd c;
  Eigen::MatrixXd A;
  Eigen::VectorXd lA, uA, lb, ub;
  int n() const { return static_cast<int>(H.rows()); }
  int m() const { return static_cast<int>(A.rows()); }
};

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniformInt(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
inline Eigen::MatrixXd gaussian(std::mt19937_64& rng, int rows, int cols) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = normal(rng);
  return M;
}

inline Eigen::MatrixXd randomSpd(std::mt19937_64& rng, int n) {
  const Eigen::MatrixXd M = gaussian(rng, n, n);
  return M.transpose() * M / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

// Sides around a value: two-sided, lower only, upper only, equality, or none.
inline void randomSides(std::mt19937_64& rng, double value, bool allowFree, double& lower, double& upper) {
  const int kind = uniformInt(rng, 0, allowFree ? 4 : 3);
  const double below = value - uniform(rng, 0.0, 1.5);
  const double above = value + uniform(rng, 0.0, 1.5);
  switch (kind) {
    case 0:
      lower = below;
      upper = above;
      break;
    case 1:
      lower = below;
      upper = kInf;
      break;
    case 2:
      lower = -kInf;
      upper = above;
      break;
    case 3: lower = upper = value; break;
    default:
      lower = -kInf;
      upper = kInf;
      break;
  }
}

struct GeneratorOptions {
  bool guaranteeFeasible = true;  // sides placed around a known point
  double equalityShare = 0.15;    // chance that a row or bound is an equality
  double duplicateShare = 0.1;    // chance that a row repeats an earlier one (scaled, maybe negated)
  double freeBoundShare = 0.3;    // chance that a variable has no bounds
  bool wildRowScales = true;      // rows scaled by 10^[-4, 4]
  bool diagonalHessian = false;   // the controllers' weighting (a separate path in the solver)
};

// A random strictly convex problem. With guaranteeFeasible the point xf lies inside every side;
// otherwise the sides are placed around random values and the problem may be infeasible.
inline Problem randomProblem(std::mt19937_64& rng, int n, int m, const GeneratorOptions& options = {}) {
  Problem p;
  p.H = randomSpd(rng, n);
  if (options.diagonalHessian) p.H = Eigen::MatrixXd(p.H.diagonal().asDiagonal());
  p.c = 2.0 * gaussian(rng, n, 1);
  const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(n, [&] { return uniform(rng, -1.0, 1.0); });
  p.A = gaussian(rng, m, n);
  p.lA.resize(m);
  p.uA.resize(m);
  for (int j = 0; j < m; ++j) {
    if (j > 0 && uniform(rng, 0.0, 1.0) < options.duplicateShare) {
      const int source = uniformInt(rng, 0, j - 1);
      p.A.row(j) = p.A.row(source) * (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * uniform(rng, 0.5, 2.0);
    } else if (options.wildRowScales && uniform(rng, 0.0, 1.0) < 0.3) {
      p.A.row(j) *= std::pow(10.0, uniform(rng, -4.0, 4.0));
    }
    const double value = options.guaranteeFeasible ? p.A.row(j).dot(xf) : p.A.row(j).norm() * uniform(rng, -1.0, 1.0);
    if (uniform(rng, 0.0, 1.0) < options.equalityShare) {
      p.lA[j] = p.uA[j] = value;
    } else {
      randomSides(rng, value, true, p.lA[j], p.uA[j]);
      if (p.lA[j] == p.uA[j]) p.uA[j] = kInf;  // equalities only via equalityShare
    }
  }
  p.lb.resize(n);
  p.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    const double value = options.guaranteeFeasible ? xf[i] : uniform(rng, -1.0, 1.0);
    if (uniform(rng, 0.0, 1.0) < options.freeBoundShare) {
      p.lb[i] = -kInf;
      p.ub[i] = kInf;
    } else if (uniform(rng, 0.0, 1.0) < options.equalityShare) {
      p.lb[i] = p.ub[i] = value;
    } else {
      randomSides(rng, value, false, p.lb[i], p.ub[i]);
      if (p.lb[i] == p.ub[i]) p.ub[i] = kInf;
    }
  }
  return p;
}

inline Status solve(Solver& solver, const Problem& p, Result& result, std::span<const ActiveSide> warm = {}) {
  if (solver.variables() != p.n() || !solver.hasHessian()) {
    solver.resize(p.n(), p.m());
    if (!solver.setHessian(p.H)) return Status::kInvalidInput;
  }
  return solver.solve(p.c, p.A, p.lA, p.uA, p.lb, p.ub, result, warm);
}

inline KktResiduals residuals(const Problem& p, const Result& r) {
  return kktResiduals({p.H, p.c, p.A, p.lA, p.uA, p.lb, p.ub}, {r.x(), r.boundMultipliers(), r.rowMultipliers()});
}

// The problem restricted to the given constraints (all others made free).
inline Problem restrictedTo(const Problem& p, std::span<const int> constraints) {
  Problem q = p;
  q.lb.setConstant(-kInf);
  q.ub.setConstant(kInf);
  q.lA.setConstant(-kInf);
  q.uA.setConstant(kInf);
  for (int k : constraints) {
    if (k < p.n()) {
      q.lb[k] = p.lb[k];
      q.ub[k] = p.ub[k];
    } else {
      q.lA[k - p.n()] = p.lA[k - p.n()];
      q.uA[k - p.n()] = p.uA[k - p.n()];
    }
  }
  return q;
}

}  // namespace dcgplan::qp::test
