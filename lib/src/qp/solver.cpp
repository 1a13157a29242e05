// Goldfarb–Idnani dual active-set method ("A numerically stable dual method for solving strictly
// convex quadratic programs", Math. Programming 27, 1983), written for small dense problems.
//
// The method keeps an "S-pair": an active set of linearly independent constraints, held as
// equalities, and the minimiser x of the objective on them, whose inequality multipliers are ≥ 0.
// Starting from such a pair (the unconstrained minimum, or a warm active set) it repeatedly picks
// the most violated constraint p and moves primal and dual variables together until p is satisfied
// (a full step: p joins the active set) or an active inequality's multiplier reaches zero first (a
// partial step: that constraint leaves). The dual objective grows monotonically; when p is linearly
// dependent on active constraints whose multipliers can only grow, the problem is infeasible.
//
// Internally every constraint is "sign · normalᵀ x ≥ right-hand side": the lower side of a bound or
// row has sign +1, the upper side sign −1. Rows are scaled to unit norm, so tolerances and the
// choice of the most violated constraint do not depend on how the caller scaled them.

#include "dcgplan/qp/solver.hpp"

#include <Eigen/Householder>
#include <Eigen/Jacobi>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dcgplan::qp {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Dual-step components below this are rounding noise (the dual step is scale free: it expresses
// the new normal in the active normals, all of unit length).
constexpr double kDualStepNoise = 1e-12;

// v ← (I − τ [1; e] [1; e]ᵀ) v: one Householder reflection of a vector. Eigen's general
// applyHouseholderOnTheLeft carries matrix machinery that dominates at these sizes.
template <typename Vector, typename Essential>
void reflect(Vector&& v, const Essential& essential, double tau) {
  if (tau == 0.0) return;
  const auto rest = v.size() - 1;
  const double w = tau * (v[0] + essential.dot(v.tail(rest)));
  v[0] -= w;
  v.tail(rest) -= w * essential;
}

}  // namespace

const char* toString(Status status) {
  switch (status) {
    case Status::kOptimal: return "optimal";
    case Status::kInfeasible: return "infeasible";
    case Status::kIterationLimit: return "iteration limit";
    case Status::kNumericalFailure: return "numerical failure";
    case Status::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

void Solver::resize(int n, int maxRows) {
  n_ = std::max(n, 0);
  hessianValid_ = false;
  hessian_.setZero(n_, n_);
  // The factor's storage is allocated here, not in solve(). LLT(n) would leave its status
  // uninitialised, and copying that is undefined behaviour; factoring the identity sets it.
  llt_.compute(Eigen::MatrixXd::Identity(n_, n_));
  invLt_.setZero(n_, n_);
  J_.setZero(n_, n_);
  R_.setZero(n_, n_);
  activeIndex_.assign(n_, -1);
  activeSign_.setZero(n_);
  multipliers_.setZero(n_);
  x_.setZero(n_);
  d_.setZero(n_);
  step_.setZero(n_);
  dualStep_.setZero(n_);
  work_.setZero(n_);
  normal_.setZero(n_);
  initialFactors_.setZero(n_, n_);
  scratch_.setZero(n_);
  householderCoeffs_.setZero(n_);
  swapWith_.assign(n_, -1);
  inverseSqrtDiagonal_.setZero(n_);
  hessianDiagonal_ = false;
  factorsExplicit_ = false;
  activeCount_ = 0;
  maxRows_ = -1;
  growRows(std::max(maxRows, 0));
}

void Solver::growRows(int maxRows) {
  if (maxRows == maxRows_) return;
  maxRows_ = maxRows;
  rowScale_.setOnes(maxRows_);
  inverseRowScale_.setOnes(maxRows_);
  rowValues_.setZero(maxRows_);
  const int total = n_ + maxRows_;
  lower_.setZero(total);
  upper_.setZero(total);
  kind_.assign(total, Kind::kFree);
  positionInActive_.assign(total, -1);
  conflict_.clear();
  conflict_.reserve(total + 1);
}

bool Solver::setHessian(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  if (H.rows() != H.cols()) {
    hessianValid_ = false;
    return false;
  }
  if (H.rows() != n_) resize(static_cast<int>(H.rows()), maxRows_);
  hessian_ = H.selfadjointView<Eigen::Lower>();
  hessianValid_ = false;
  if (!hessian_.allFinite()) return false;
  llt_.compute(hessian_);
  if (llt_.info() != Eigen::Success) return false;
  // Reject factors whose pivots are negligible against the largest: H is not numerically definite.
  if (n_ > 0) {
    const auto diagonal = llt_.matrixLLT().diagonal();
    if (!(diagonal.minCoeff() > 1e-12 * diagonal.maxCoeff())) return false;
  }
  invLt_.setIdentity();
  llt_.matrixL().solveInPlace(invLt_);  // L⁻¹
  invLt_.transposeInPlace();            // L⁻ᵀ
  // A diagonal H (the common controller weighting) makes L⁻¹ a scaling.
  hessianDiagonal_ = hessian_.isDiagonal(0.0);
  inverseSqrtDiagonal_ = invLt_.diagonal();
  hessianValid_ = true;
  return true;
}

void Solver::classify(int k, double lower, double upper) {
  if (lower > upper) {  // crossed by rounding only (a real crossing is reported before)
    lower = upper = 0.5 * (lower + upper);
  }
  lower_[k] = lower;
  upper_[k] = upper;
  if (lower == upper)
    kind_[k] = Kind::kEquality;
  else if (lower == -kInfinity && upper == kInfinity)
    kind_[k] = Kind::kFree;
  else
    kind_[k] = Kind::kInequality;
}

Status Solver::prepareConstraints(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::VectorXd>& lA,
                                  const Eigen::Ref<const Eigen::VectorXd>& uA,
                                  const Eigen::Ref<const Eigen::VectorXd>& lb,
                                  const Eigen::Ref<const Eigen::VectorXd>& ub) {
  conflict_.clear();
  const double tol = options_.primalTolerance;
  auto crossed = [tol](double lower, double upper) {
    if (lower == kInfinity || upper == -kInfinity) return true;  // x ≥ +inf or x ≤ −inf
    return lower - upper > tol * (1.0 + std::max(std::abs(lower), std::abs(upper)));
  };
  for (int i = 0; i < n_; ++i) {
    if (std::isnan(lb[i]) || std::isnan(ub[i])) return Status::kInvalidInput;
    if (crossed(lb[i], ub[i])) {
      conflict_.push_back(i);
      return Status::kInfeasible;
    }
    classify(i, lb[i], ub[i]);
  }
  // Row norms column by column: contiguous, vectorised reads of A.
  auto norms = rowScale_.head(m_);
  norms.setZero();
  if (m_ > 0)
    for (int i = 0; i < n_; ++i) norms += A.col(i).cwiseAbs2();
  norms = norms.cwiseSqrt();
  for (int j = 0; j < m_; ++j) {
    const int k = n_ + j;
    if (std::isnan(lA[j]) || std::isnan(uA[j])) return Status::kInvalidInput;
    const double norm = norms[j];
    if (!std::isfinite(norm)) return Status::kInvalidInput;
    if (norm < std::numeric_limits<double>::min()) {
      // A zero row constrains nothing, but 0 must lie within its bounds.
      rowScale_[j] = 1.0;
      inverseRowScale_[j] = 0.0;
      if (lA[j] > tol || uA[j] < -tol) {
        conflict_.push_back(k);
        return Status::kInfeasible;
      }
      lower_[k] = lA[j];
      upper_[k] = uA[j];
      kind_[k] = Kind::kFree;
      continue;
    }
    inverseRowScale_[j] = 1.0 / norm;
    const double lower = lA[j] * inverseRowScale_[j];
    const double upper = uA[j] * inverseRowScale_[j];
    if (crossed(lower, upper)) {
      conflict_.push_back(k);
      return Status::kInfeasible;
    }
    classify(k, lower, upper);
  }
  return Status::kOptimal;
}

void Solver::transformNormal(int k, double sign) {
  if (k < n_) {
    d_ = sign * J_.row(k).transpose();  // Jᵀ eₖ: a bound's normal costs O(n), not O(n²)
  } else {
    normal_ = (sign * inverseRowScale_[k - n_]) * A_->row(k - n_).transpose();
    d_.noalias() = J_.transpose() * normal_;
  }
}

double Solver::normalDotX(int k) const { return k < n_ ? x_[k] : A_->row(k - n_).dot(x_) * inverseRowScale_[k - n_]; }

bool Solver::appendToFactors(int constraint, double sign, double multiplier) {
  const int q = activeCount_;
  if (q >= n_) return false;
  // Transform the null-space columns of J so that Jᵀ n has a single non-zero below position q: a
  // Householder reflection of d₂ (one pass over J₂), or a column swap when d₂ is already a
  // multiple of a unit vector (common for bounds when H is diagonal).
  auto tail = d_.tail(n_ - q);
  const double nullNorm = tail.norm();
  if (!(nullNorm > options_.dependenceTolerance * d_.norm())) return false;
  int nonZeros = 0, last = 0;
  for (int j = 0; j < tail.size(); ++j)
    if (tail[j] != 0.0) ++nonZeros, last = j;
  if (nonZeros == 1) {
    if (last != 0) {
      J_.col(q).swap(J_.col(q + last));
      std::swap(tail[0], tail[last]);
    }
  } else {
    double tau = 0.0, beta = 0.0;
    tail.makeHouseholderInPlace(tau, beta);
    J_.rightCols(n_ - q).applyHouseholderOnTheRight(tail.tail(n_ - q - 1), tau, work_.data());
    tail.setZero();
    tail[0] = beta;
  }
  R_.col(q).head(q + 1) = d_.head(q + 1);
  activeIndex_[q] = constraint;
  activeSign_[q] = sign;
  multipliers_[q] = multiplier;
  positionInActive_[constraint] = q;
  activeCount_ = q + 1;
  return true;
}

void Solver::removeFromFactors(int position) {
  const int q = activeCount_;
  positionInActive_[activeIndex_[position]] = -1;
  for (int col = position; col + 1 < q; ++col) {
    R_.col(col).head(col + 2) = R_.col(col + 1).head(col + 2);
    activeIndex_[col] = activeIndex_[col + 1];
    activeSign_[col] = activeSign_[col + 1];
    multipliers_[col] = multipliers_[col + 1];
    positionInActive_[activeIndex_[col]] = col;
  }
  // R is now upper Hessenberg from column `position` on: restore it with rotations of adjacent rows,
  // applying the same rotations to the corresponding columns of J.
  Eigen::JacobiRotation<double> rotation;
  for (int col = position; col + 1 < q; ++col) {
    const double below = R_(col + 1, col);
    if (below == 0.0) continue;
    double radius = 0.0;
    rotation.makeGivens(R_(col, col), below, &radius);
    R_(col, col) = radius;
    R_(col + 1, col) = 0.0;
    const int rest = q - 2 - col;  // columns right of col in the shrunk R
    if (rest > 0) R_.block(col, col + 1, 2, rest).applyOnTheLeft(0, 1, rotation.adjoint());
    J_.applyOnTheRight(col, col + 1, rotation);
  }
  activeCount_ = q - 1;
}

void Solver::solveActiveSubproblem(const Eigen::Ref<const Eigen::VectorXd>& c) {
  // With w = Jᵀc and v = R⁻ᵀ b: x = J₁ v − J₂ w₂ and multipliers u = R⁻¹ (v + w₁).
  const int q = activeCount_;
  work_.noalias() = J_.transpose() * c;
  auto v = dualStep_.head(q);
  for (int i = 0; i < q; ++i) v[i] = rightHandSide(activeIndex_[i], activeSign_[i]);
  const auto Rq = R_.topLeftCorner(q, q);
  Rq.triangularView<Eigen::Upper>().transpose().solveInPlace(v);
  x_.noalias() = -J_.rightCols(n_ - q) * work_.tail(n_ - q);
  x_.noalias() += J_.leftCols(q) * v;
  auto u = multipliers_.head(q);
  u = v + work_.head(q);
  Rq.triangularView<Eigen::Upper>().solveInPlace(u);
}

void Solver::applyInverseFactor(Eigen::Ref<Eigen::VectorXd> v) {
  if (hessianDiagonal_)
    v.array() *= inverseSqrtDiagonal_.array();
  else {
    scratch_.noalias() = invLt_.triangularView<Eigen::Upper>().transpose() * v;  // L⁻¹ v
    v = scratch_;
  }
}

void Solver::applyInitialTransformation(int j, Eigen::Ref<Eigen::VectorXd> v) const {
  if (swapWith_[j] >= 0)
    std::swap(v[j], v[swapWith_[j]]);
  else
    reflect(v.tail(n_ - j), initialFactors_.col(j).tail(n_ - j - 1), householderCoeffs_[j]);
}

void Solver::appendInitial(int k, double sign) {
  // Left-looking QR of L⁻¹ N, one column at a time: bring the new column up to date with the
  // transformations so far, then map its part below row q onto row q, by a swap when that part has
  // a single non-zero (a bound with diagonal H), else by a Householder reflection.
  const int q = activeCount_;
  auto column = initialFactors_.col(q);
  if (k < n_) {
    column.setZero();
    column[k] = sign;
  } else {
    column = (sign * inverseRowScale_[k - n_]) * A_->row(k - n_).transpose();
  }
  applyInverseFactor(column);
  const double length = column.norm();
  for (int j = 0; j < q; ++j) applyInitialTransformation(j, column);
  auto tail = column.tail(n_ - q);
  if (!(tail.norm() > options_.dependenceTolerance * length)) return;  // dependent: skip it
  int nonZeros = 0, last = 0;
  for (int j = 0; j < tail.size(); ++j)
    if (tail[j] != 0.0) ++nonZeros, last = j;
  double beta = 0.0;
  if (nonZeros == 1) {
    swapWith_[q] = q + last;
    beta = tail[last];
    tail.setZero();
  } else {
    swapWith_[q] = -1;
    tail.makeHouseholderInPlace(householderCoeffs_[q], beta);
  }
  R_.col(q).head(q) = column.head(q);
  R_(q, q) = beta;
  activeIndex_[q] = k;
  activeSign_[q] = sign;
  multipliers_[q] = 0.0;
  positionInActive_[k] = q;
  activeCount_ = q + 1;
}

void Solver::solveInitialSubproblem(const Eigen::Ref<const Eigen::VectorXd>& c) {
  // The formulas of solveActiveSubproblem with J = L⁻ᵀ Q applied through its factors:
  // h = Qᵀ L⁻¹ c, v = R⁻ᵀ b, x = L⁻ᵀ Q [v; −h₂], u = R⁻¹ (v + h₁).
  const int q = activeCount_;
  Eigen::VectorXd& h = step_;
  h = c;
  applyInverseFactor(h);
  for (int j = 0; j < q; ++j) applyInitialTransformation(j, h);
  auto v = dualStep_.head(q);
  for (int i = 0; i < q; ++i) v[i] = rightHandSide(activeIndex_[i], activeSign_[i]);
  const auto Rq = R_.topLeftCorner(q, q);
  Rq.triangularView<Eigen::Upper>().transpose().solveInPlace(v);
  auto u = multipliers_.head(q);
  u = v + h.head(q);
  Rq.triangularView<Eigen::Upper>().solveInPlace(u);
  x_.head(q) = v;
  x_.tail(n_ - q) = -h.tail(n_ - q);
  for (int j = q - 1; j >= 0; --j) applyInitialTransformation(j, x_);
  if (hessianDiagonal_) {
    x_.array() *= inverseSqrtDiagonal_.array();
  } else {
    scratch_.noalias() = invLt_.triangularView<Eigen::Upper>() * x_;
    x_ = scratch_;
  }
}

void Solver::formExplicitFactors() {
  // J = L⁻ᵀ Q = L⁻ᵀ T₀ T₁ … T_{q−1}, each T a swap or a reflection.
  if (factorsExplicit_) return;
  J_ = invLt_;
  for (int j = 0; j < activeCount_; ++j) {
    if (swapWith_[j] >= 0)
      J_.col(j).swap(J_.col(swapWith_[j]));
    else
      J_.rightCols(n_ - j).applyHouseholderOnTheRight(initialFactors_.col(j).tail(n_ - j - 1), householderCoeffs_[j],
                                                      work_.data());
  }
  factorsExplicit_ = true;
}

Status Solver::setInitialActiveSet(const Eigen::Ref<const Eigen::VectorXd>& c, std::span<const ActiveSide> warmStart) {
  // The initial set is factorised as a QR of L⁻¹ N kept in Householder form; J is formed only when
  // the iteration needs it. A warm start that is already optimal never pays for J.
  factorsExplicit_ = false;
  activeCount_ = 0;
  const int total = n_ + m_;
  std::fill(positionInActive_.begin(), positionInActive_.begin() + total, -1);
  // Bounds first (with diagonal H they factorise as mere swaps), then rows; within each, equalities
  // before warm-start inequalities. A constraint dependent on those before it is skipped: if it is
  // then violated, the iteration adds it (exchanging it for an inequality) or reports a conflict.
  const bool warm = static_cast<int>(warmStart.size()) == total;
  auto appendRange = [&](int begin, int end) {
    for (int k = begin; k < end && activeCount_ < n_; ++k)
      if (kind_[k] == Kind::kEquality) appendInitial(k, 1.0);
    if (!warm) return;
    for (int k = begin; k < end && activeCount_ < n_; ++k) {
      if (kind_[k] != Kind::kInequality) continue;
      if (warmStart[k] == ActiveSide::kLower && lower_[k] > -kInfinity) appendInitial(k, 1.0);
      if (warmStart[k] == ActiveSide::kUpper && upper_[k] < kInfinity) appendInitial(k, -1.0);
    }
  };
  appendRange(0, n_);
  appendRange(n_, total);
  solveInitialSubproblem(c);
  // Drop inequalities with negative multipliers (a stale warm start) until the pair is dual
  // feasible, the invariant the dual method starts from.
  for (;;) {
    int worst = -1;
    double worstValue = 0.0;
    for (int i = 0; i < activeCount_; ++i) {
      if (kind_[activeIndex_[i]] != Kind::kInequality) continue;
      if (multipliers_[i] < worstValue) {
        worstValue = multipliers_[i];
        worst = i;
      }
    }
    if (worst < 0) break;
    formExplicitFactors();
    removeFromFactors(worst);
    solveActiveSubproblem(c);
  }
  if (!x_.allFinite()) return Status::kNumericalFailure;
  return Status::kOptimal;
}

void Solver::reportConflict(int violated) {
  // Here n_p = Σ r_j n_j with r_j ≤ 0 for every active inequality: p together with the active
  // constraints carrying a non-zero r_j admits no common point (a Farkas certificate).
  conflict_.clear();
  conflict_.push_back(violated);
  for (int i = 0; i < activeCount_; ++i)
    if (std::abs(dualStep_[i]) > kDualStepNoise) conflict_.push_back(activeIndex_[i]);
  std::sort(conflict_.begin(), conflict_.end());
}

Status Solver::verifyFeasible() const {
  // Active constraints hold by construction and the scan above ignores violations within rounding
  // noise, unless the factors lost accuracy (nearly dependent normals, huge steps) or the iterate is
  // so large that rounding exceeds the tolerance: then report failure rather than claim an optimum.
  const double tol = options_.primalTolerance;
  for (int k = 0; k < n_ + m_; ++k) {
    if (kind_[k] == Kind::kFree) continue;
    const double value = k < n_ ? x_[k] : rowValues_[k - n_];  // x is unchanged since the scan
    if (lower_[k] - value > tol * (1.0 + std::abs(lower_[k])) || value - upper_[k] > tol * (1.0 + std::abs(upper_[k])))
      return Status::kNumericalFailure;
  }
  return Status::kOptimal;
}

Status Solver::iterate() {
  const int total = n_ + m_;
  const int maxIterations = options_.maxIterations > 0 ? options_.maxIterations : 10 * total + 10;
  const double tol = options_.primalTolerance;
  const double dependence2 = options_.dependenceTolerance * options_.dependenceTolerance;
  for (;;) {
    // Pick the most violated constraint (rows are unit norm, so violations compare directly).
    rowValues_.head(m_).noalias() = *A_ * x_;
    rowValues_.head(m_).array() *= inverseRowScale_.head(m_).array();
    // Rounding bound of a unit-norm row's value: violations below it are noise, not information.
    const double noise = 2.0 * n_ * std::numeric_limits<double>::epsilon() * x_.norm();
    int violated = -1;
    double sign = 0.0;
    double worst = 0.0;
    for (int k = 0; k < total; ++k) {
      if (kind_[k] == Kind::kFree || positionInActive_[k] >= 0) continue;
      const double value = k < n_ ? x_[k] : rowValues_[k - n_];
      if (value < lower_[k]) {
        const double violation = lower_[k] - value;
        if (violation > worst && violation > tol * (1.0 + std::abs(lower_[k])) + noise) {
          worst = violation;
          violated = k;
          sign = 1.0;
        }
      } else if (value > upper_[k]) {
        const double violation = value - upper_[k];
        if (violation > worst && violation > tol * (1.0 + std::abs(upper_[k])) + noise) {
          worst = violation;
          violated = k;
          sign = -1.0;
        }
      }
    }
    if (violated < 0) return verifyFeasible();

    // Add `violated`, dropping blocking inequalities on the way.
    formExplicitFactors();
    double candidateMultiplier = 0.0;
    for (;;) {
      if (++iterations_ > maxIterations) return Status::kIterationLimit;
      const int q = activeCount_;
      transformNormal(violated, sign);
      const double length2 = d_.squaredNorm();
      const double nullPart2 = d_.tail(n_ - q).squaredNorm();
      const bool dependent = nullPart2 <= dependence2 * length2;

      auto r = dualStep_.head(q);
      r = d_.head(q);
      R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r);

      // Partial step: the largest dual step keeping active inequality multipliers ≥ 0.
      double partial = kInfinity;
      int blocking = -1;
      for (int i = 0; i < q; ++i) {
        if (kind_[activeIndex_[i]] != Kind::kInequality || !(r[i] > kDualStepNoise)) continue;
        const double ratio = std::max(multipliers_[i], 0.0) / r[i];
        if (ratio < partial) {
          partial = ratio;
          blocking = i;
        }
      }

      if (dependent) {
        if (blocking < 0) {
          reportConflict(violated);
          return Status::kInfeasible;
        }
        // Dual-only step: shift weight from the blocking constraint to `violated`, then drop it.
        multipliers_.head(q) -= partial * r;
        candidateMultiplier += partial;
        removeFromFactors(blocking);
        continue;
      }

      // Full step: the primal step along J₂ d₂ that makes `violated` hold with equality.
      const double slack = sign * normalDotX(violated) - rightHandSide(violated, sign);
      const double full = std::max(-slack / nullPart2, 0.0);
      step_.noalias() = J_.rightCols(n_ - q) * d_.tail(n_ - q);
      const double t = std::min(full, partial);
      if (!std::isfinite(t)) return Status::kNumericalFailure;
      x_ += t * step_;
      multipliers_.head(q) -= t * r;
      candidateMultiplier += t;
      if (full <= partial) {
        if (!appendToFactors(violated, sign, candidateMultiplier)) return Status::kNumericalFailure;
        break;
      }
      removeFromFactors(blocking);
    }
  }
}

void Solver::writeResult(const Eigen::Ref<const Eigen::VectorXd>& c, Status status, Result& result) {
  result.status_ = status;
  result.iterations_ = iterations_;
  result.x_ = x_;
  result.boundMultipliers_.setZero(n_);
  // reserve() first, so that later solves with up to maxRows rows reuse the storage.
  result.rowMultipliers_.reserve(maxRows_);
  result.rowMultipliers_.assign(m_, 0.0);
  result.activeSet_.reserve(n_ + maxRows_);
  result.activeSet_.assign(n_ + m_, ActiveSide::kInactive);
  for (int i = 0; i < activeCount_; ++i) {
    const int k = activeIndex_[i];
    const double value = multipliers_[i] * activeSign_[i];
    if (k < n_)
      result.boundMultipliers_[k] = value;
    else
      result.rowMultipliers_[k - n_] = value / rowScale_[k - n_];
    result.activeSet_[k] = kind_[k] == Kind::kEquality ? ActiveSide::kEquality
                           : activeSign_[i] > 0        ? ActiveSide::kLower
                                                       : ActiveSide::kUpper;
  }
  result.conflicting_.reserve(n_ + maxRows_ + 1);
  result.conflicting_.assign(conflict_.begin(), conflict_.end());
  if (status == Status::kInfeasible) {
    result.objective_ = kInfinity;
  } else if (status == Status::kInvalidInput) {
    result.objective_ = 0.0;
  } else {
    work_.noalias() = hessian_ * x_;
    result.objective_ = 0.5 * x_.dot(work_) + c.dot(x_);
  }
}

Status Solver::solve(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::VectorXd>& lA, const Eigen::Ref<const Eigen::VectorXd>& uA,
                     const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub,
                     Result& result, std::span<const ActiveSide> warmStart) {
  iterations_ = 0;
  activeCount_ = 0;
  conflict_.clear();
  const auto m = static_cast<int>(A.rows());
  const bool shapesMatch = c.size() == n_ && (m == 0 || A.cols() == n_) && lA.size() == m && uA.size() == m &&
                           lb.size() == n_ && ub.size() == n_;
  if (!hessianValid_ || !shapesMatch || !c.allFinite()) {
    m_ = 0;
    x_.setZero();
    activeCount_ = 0;
    writeResult(c, Status::kInvalidInput, result);
    return Status::kInvalidInput;
  }
  if (m > maxRows_) growRows(m);  // allocates: size the workspace for the largest problem
  m_ = m;
  A_ = &A;

  Status status = prepareConstraints(A, lA, uA, lb, ub);
  if (status == Status::kOptimal)
    status = setInitialActiveSet(c, warmStart);
  else {
    J_ = invLt_;
    factorsExplicit_ = true;
    activeCount_ = 0;
    solveActiveSubproblem(c);  // report the unconstrained minimiser alongside the failure
  }
  if (status == Status::kOptimal) status = iterate();
  if (status == Status::kOptimal && !x_.allFinite()) status = Status::kNumericalFailure;
  writeResult(c, status, result);
  A_ = nullptr;
  return status;
}

}  // namespace dcgplan::qp
