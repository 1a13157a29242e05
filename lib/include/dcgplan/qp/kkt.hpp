#pragma once
// Karush–Kuhn–Tucker residuals of a candidate QP solution, in the caller's units; the independent
// check used by the tests and handy when debugging a controller. Same problem and multiplier
// convention as solver.hpp: H x + c = zb + Aᵀ zA at a solution.

#include <Eigen/Core>

namespace dcgplan::qp {

struct KktResiduals {
  double stationarity = 0.0;     // ‖H x + c − zb − Aᵀ zA‖∞
  double primal = 0.0;           // largest violation of a bound or row
  double dual = 0.0;             // largest multiplier pushing against a side that is ±inf
  double complementarity = 0.0;  // largest |multiplier · distance to the side it pushes against|
  double max() const;
};

// A QP as solver.hpp states it, min ½ xᵀ H x + cᵀ x s.t. lA <= A x <= uA, lb <= x <= ub, and a
// candidate solution with its multipliers (zb for the bounds, zA for the rows).
struct KktProblem {
  Eigen::Ref<const Eigen::MatrixXd> H;
  Eigen::Ref<const Eigen::VectorXd> c;
  Eigen::Ref<const Eigen::MatrixXd> A;
  Eigen::Ref<const Eigen::VectorXd> lA, uA, lb, ub;
};
struct KktCandidate {
  Eigen::Ref<const Eigen::VectorXd> x, boundMultipliers, rowMultipliers;
};

KktResiduals kktResiduals(const KktProblem& problem, const KktCandidate& candidate);

}  // namespace dcgplan::qp
