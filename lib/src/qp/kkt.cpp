#include "dcgplan/qp/kkt.hpp"

#include <algorithm>
#include <cmath>

namespace dcgplan::qp {
namespace {

// Folds one constraint (value, its sides, its multiplier) into the residuals.
void accumulate(double value, double lower, double upper, double multiplier, KktResiduals& r) {
  r.primal = std::max({r.primal, lower - value, value - upper});
  const double pushUp = std::max(multiplier, 0.0);     // lower side active
  const double pushDown = std::max(-multiplier, 0.0);  // upper side active
  if (std::isfinite(lower))
    r.complementarity = std::max(r.complementarity, pushUp * std::abs(value - lower));
  else
    r.dual = std::max(r.dual, pushUp);
  if (std::isfinite(upper))
    r.complementarity = std::max(r.complementarity, pushDown * std::abs(upper - value));
  else
    r.dual = std::max(r.dual, pushDown);
}

}  // namespace

double KktResiduals::max() const { return std::max({stationarity, primal, dual, complementarity}); }

KktResiduals kktResiduals(const KktProblem& problem, const KktCandidate& candidate) {
  const auto& [H, c, A, lA, uA, lb, ub] = problem;
  const auto& [x, boundMultipliers, rowMultipliers] = candidate;
  KktResiduals r;
  Eigen::VectorXd gradient = H * x + c - boundMultipliers;
  if (A.rows() > 0) gradient -= A.transpose() * rowMultipliers;
  r.stationarity = gradient.lpNorm<Eigen::Infinity>();
  for (Eigen::Index i = 0; i < x.size(); ++i) accumulate(x[i], lb[i], ub[i], boundMultipliers[i], r);
  if (A.rows() > 0) {
    const Eigen::VectorXd values = A * x;
    for (Eigen::Index j = 0; j < A.rows(); ++j) accumulate(values[j], lA[j], uA[j], rowMultipliers[j], r);
  }
  return r;
}

}  // namespace dcgplan::qp
