#pragma once
// Dense strictly convex QP solver: the dual active-set method of Goldfarb and Idnani, with
// Householder/Givens updates of its factors (never a refactorisation per iteration) and warm start
// from a previous active set.
//
//   minimise    ½ xᵀ H x + cᵀ x                 x ∈ ℝⁿ, H (n×n) symmetric positive definite
//   subject to  lb ≤ x ≤ ub                     lb, ub ∈ ℝⁿ   (entries may be ±inf)
//               lA ≤ A x ≤ uA                   A (m×n), lA, uA ∈ ℝᵐ (entries may be ±inf)
//
// An equality is a row (or bound) with lower == upper. Constraint indices, used by the active set
// and by the conflict report: 0 … n−1 are the bounds on x₀ … xₙ₋₁, n … n+m−1 are the rows of A.
//
// Multipliers (sign convention): at the solution
//   H x + c = zb + Aᵀ zA,
// with zb (n) the bound multipliers and zA (m) the row multipliers; an entry is ≥ 0 when its lower
// side is active, ≤ 0 when its upper side is active, free for an equality, 0 when inactive.
//
// Typical use, one solver per controller: resize(n, maxRows) once, setHessian(H) whenever H
// changes (it factorises H; the factor is reused by every solve), then solve() each control step,
// passing the previous step's Result::activeSet() as the warm start. After the first solve of a given
// size, solve() performs no heap allocation, also when the number of rows varies up to maxRows,
// provided the arguments bind to Eigen::Ref without a copy (Eigen::MatrixXd / VectorXd, or blocks
// of them with unit inner stride). solve() never throws.
//
// Warm start: a dual method needs no primal starting point, so the warm start is the active set
// alone; the minimiser on that set is computed from it. Stale entries cost iterations, not accuracy.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace dcgplan::qp {

enum class Status : std::uint8_t {
  kOptimal,           // x is the minimiser (to the tolerances of Options)
  kInfeasible,        // no x satisfies the constraints; Result::conflicting names a conflicting subset
  kIterationLimit,    // Options::maxIterations active-set changes without reaching the optimum
  kNumericalFailure,  // a factor update broke down (non-finite values, lost independence)
  kInvalidInput,      // dimensions do not match, NaN in the data, or no valid Hessian was set
};
const char* toString(Status status);

// Which side of a constraint is active. Equality: the constraint has lower == upper.
enum class ActiveSide : std::uint8_t { kInactive, kLower, kUpper, kEquality };

struct Options {
  // Bound on active-set changes per solve; 0 selects 10 (n + m) + 10.
  int maxIterations = 0;
  // A constraint counts as satisfied when violated by at most primalTolerance (1 + |bound|), measured
  // on rows scaled to unit Euclidean norm (rows are normalised internally, so scale does not matter).
  double primalTolerance = 1e-10;
  // A constraint whose normal, in the metric of H, has a component orthogonal to the span of the
  // active normals smaller than this fraction of its length is treated as linearly dependent.
  double dependenceTolerance = 1e-10;
};

// The outcome of a solve. The solver fills it in place; its storage keeps its capacity when the
// number of rows changes between solves, so reusing one Result keeps solves allocation free.
class Result {
 public:
  Status status() const { return status_; }
  const Eigen::VectorXd& x() const { return x_; }  // n; for non-optimal statuses the last iterate
  const Eigen::VectorXd& boundMultipliers() const { return boundMultipliers_; }  // n, zb above
  Eigen::Map<const Eigen::VectorXd> rowMultipliers() const {                     // m, zA above
    return {rowMultipliers_.data(), static_cast<Eigen::Index>(rowMultipliers_.size())};
  }
  // n + m sides, bounds first; pass it to the next solve as its warm start.
  const std::vector<ActiveSide>& activeSet() const { return activeSet_; }
  // Infeasible: sorted constraint indices that cannot hold together (a subset, as far as the method
  // can tell: the violated constraint and the active ones it is a combination of).
  const std::vector<int>& conflicting() const { return conflicting_; }
  int iterations() const { return iterations_; }   // active-set changes after the initial set
  double objective() const { return objective_; }  // ½ xᵀHx + cᵀx (+inf when infeasible)

 private:
  friend class Solver;
  Status status_ = Status::kInvalidInput;
  Eigen::VectorXd x_;
  Eigen::VectorXd boundMultipliers_;
  std::vector<double> rowMultipliers_;
  std::vector<ActiveSide> activeSet_;
  std::vector<int> conflicting_;
  int iterations_ = 0;
  double objective_ = 0.0;
};

class Solver {
 public:
  Solver() = default;
  Solver(int n, int maxRows) { resize(n, maxRows); }

  // Sizes the workspace for n variables and up to maxRows rows of A. Allocates; call it once.
  // Discards the Hessian.
  void resize(int n, int maxRows);

  // Factorises H (n×n, symmetric positive definite; only its lower triangle is read). Returns false,
  // and leaves the solver without a Hessian, when H is not numerically positive definite or its size
  // is not n. Resizes (and allocates) when H's size differs from the workspace's n.
  bool setHessian(const Eigen::Ref<const Eigen::MatrixXd>& H);
  bool hasHessian() const { return hessianValid_; }

  // Solves the QP for the Hessian last set. A has m ≤ maxRows rows (more rows grow the workspace,
  // which allocates); A may have zero rows. warmStart, if not empty, is an active set of size n + m
  // (typically the previous Result::activeSet()): its constraints are tried first, and stale or wrong
  // entries (dependent, no longer dual feasible, or naming an infinite side) are dropped, so any warm
  // start reaches the same optimum as a cold start. A warm start of the wrong size is ignored.
  // The return value equals result.status().
  Status solve(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& A,
               const Eigen::Ref<const Eigen::VectorXd>& lA, const Eigen::Ref<const Eigen::VectorXd>& uA,
               const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub, Result& result,
               std::span<const ActiveSide> warmStart = {});

  Options& options() { return options_; }
  const Options& options() const { return options_; }
  int variables() const { return n_; }
  int maxRows() const { return maxRows_; }

 private:
  enum class Kind : std::uint8_t { kFree, kInequality, kEquality };

  Status prepareConstraints(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& lA,
                            const Eigen::Ref<const Eigen::VectorXd>& uA, const Eigen::Ref<const Eigen::VectorXd>& lb,
                            const Eigen::Ref<const Eigen::VectorXd>& ub);
  void classify(int constraint, double lower, double upper);
  Status setInitialActiveSet(const Eigen::Ref<const Eigen::VectorXd>& c, std::span<const ActiveSide> warmStart);
  void solveActiveSubproblem(const Eigen::Ref<const Eigen::VectorXd>& c);
  void applyInverseFactor(Eigen::Ref<Eigen::VectorXd> v);  // v ← L⁻¹ v
  void appendInitial(int constraint, double sign);
  void applyInitialTransformation(int j, Eigen::Ref<Eigen::VectorXd> v) const;  // v ← T_j v
  void solveInitialSubproblem(const Eigen::Ref<const Eigen::VectorXd>& c);
  void formExplicitFactors();
  void growRows(int maxRows);
  Status iterate();
  Status verifyFeasible() const;
  void transformNormal(int constraint, double sign);                     // d = Jᵀ (sign · normal)
  bool appendToFactors(int constraint, double sign, double multiplier);  // uses d_; false: dependent
  void removeFromFactors(int position);
  double normalDotX(int constraint) const;
  double rightHandSide(int constraint, double sign) const {
    return sign > 0 ? lower_[constraint] : -upper_[constraint];
  }
  void reportConflict(int violated);
  void writeResult(const Eigen::Ref<const Eigen::VectorXd>& c, Status status, Result& result);

  Options options_;
  int n_ = 0;
  int maxRows_ = 0;
  int m_ = 0;
  bool hessianValid_ = false;

  Eigen::MatrixXd hessian_;              // n×n, kept for the objective value
  Eigen::LLT<Eigen::MatrixXd> llt_;      // H = L Lᵀ
  Eigen::MatrixXd invLt_;                // L⁻ᵀ (upper triangular): the factor J of an empty active set
  bool hessianDiagonal_ = false;         // then L⁻ᵀ = diag(inverseSqrtDiagonal_)
  Eigen::VectorXd inverseSqrtDiagonal_;  // n, diagonal of L⁻ᵀ

  // Constraints, bounds first. Row j of A is used as the unit normal A.row(j) / ‖A.row(j)‖ without
  // being copied: A_ points at the caller's matrix during solve().
  const Eigen::Ref<const Eigen::MatrixXd>* A_ = nullptr;
  Eigen::VectorXd rowScale_;           // maxRows, ‖row j‖ (1 for a zero row)
  Eigen::VectorXd inverseRowScale_;    // maxRows, 1 / ‖row j‖ (0 for a zero row)
  Eigen::VectorXd lower_, upper_;      // n + maxRows, scaled like the rows
  std::vector<Kind> kind_;             // n + maxRows
  std::vector<int> positionInActive_;  // n + maxRows, −1 when inactive

  // Goldfarb–Idnani factors of the q active normals N (n×q, signed): with H = L Lᵀ and
  // L⁻¹ N = Q [R; 0] (Q orthogonal), J = L⁻ᵀ Q. Then Jᵀ N = [R; 0]: the first q columns of J span
  // the active normals' range, the others their null space, both orthonormal in the metric of H.
  Eigen::MatrixXd J_;    // n×n
  Eigen::MatrixXd R_;    // n×n, upper triangular in its leading q×q block
  int activeCount_ = 0;  // q
  // The initial active set is factorised first as L⁻¹ N = T₀ … T_{q−1} [R; 0], each T_j a swap of
  // entries j and swapWith_[j] or a Householder reflection (essential part below the diagonal of
  // initialFactors_, coefficient householderCoeffs_[j]); J_ is formed from them only once the
  // iteration needs it (factorsExplicit_).
  Eigen::MatrixXd initialFactors_;     // n×n
  Eigen::VectorXd householderCoeffs_;  // n
  std::vector<int> swapWith_;          // n, −1 for a reflection
  bool factorsExplicit_ = false;
  std::vector<int> activeIndex_;  // n, constraint index of each active position
  Eigen::VectorXd activeSign_;    // n, +1: lower side (normal +a), −1: upper side (normal −a)
  Eigen::VectorXd multipliers_;   // n, ≥ 0 for inequalities (in the signed-normal convention)

  Eigen::VectorXd x_;          // n, current iterate
  Eigen::VectorXd d_;          // n, Jᵀ n_p
  Eigen::VectorXd step_;       // n, primal direction J₂ d₂
  Eigen::VectorXd dualStep_;   // n, R⁻¹ d₁
  Eigen::VectorXd work_;       // n
  Eigen::VectorXd normal_;     // n, a row's unit normal, gathered contiguously
  Eigen::VectorXd scratch_;    // n, target of triangular products
  Eigen::VectorXd rowValues_;  // maxRows, unit-normal rows times x
  std::vector<int> conflict_;  // n + maxRows + 1 capacity
  int iterations_ = 0;
};

}  // namespace dcgplan::qp
