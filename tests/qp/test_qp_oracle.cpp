// The solver against a brute-force oracle on small problems.
//
// The oracle enumerates active sets (each constraint inactive, at its lower or at its upper side)
// of at most n constraints, solves each equality-constrained KKT system and keeps the first point
// that is primal and dual feasible. For a strictly convex QP that point is the unique optimum: some
// multiplier vector with linearly independent support exists whenever the problem is feasible, so
// finding none means the problem is infeasible.

#include <catch2/catch.hpp>

#include <algorithm>
#include <optional>
#include <vector>

#include "instrumented.hpp"

#include "qp_test_problems.hpp"

namespace dcgplan::qp::test {
namespace {

class Oracle {
 public:
  explicit Oracle(const Problem& p) : p_(p), n_(p.n()), total_(p.n() + p.m()) {
    // Work on unit-norm rows so feasibility tolerances mean the same for every row.
    normals_.resize(n_, total_);
    lower_.resize(total_);
    upper_.resize(total_);
    normals_.leftCols(n_).setIdentity();
    lower_.head(n_) = p.lb;
    upper_.head(n_) = p.ub;
    for (int j = 0; j < p.m(); ++j) {
      const double norm = p.A.row(j).norm();
      normals_.col(n_ + j) = p.A.row(j).transpose() / norm;
      lower_[n_ + j] = p.lA[j] / norm;
      upper_[n_ + j] = p.uA[j] / norm;
    }
  }

  std::optional<Eigen::VectorXd> solve() {
    found_.reset();
    chosen_.clear();
    signs_.clear();
    enumerate(0);
    return found_;
  }

 private:
  void enumerate(int k) {
    if (found_) return;
    if (k == total_) {
      evaluate();
      return;
    }
    enumerate(k + 1);  // inactive
    if (static_cast<int>(chosen_.size()) == n_) return;
    const bool equality = lower_[k] == upper_[k];
    if (std::isfinite(lower_[k])) {
      chosen_.push_back(k);
      signs_.push_back(equality ? 0.0 : 1.0);
      enumerate(k + 1);
      chosen_.pop_back();
      signs_.pop_back();
    }
    if (std::isfinite(upper_[k]) && !equality) {
      chosen_.push_back(k);
      signs_.push_back(-1.0);
      enumerate(k + 1);
      chosen_.pop_back();
      signs_.pop_back();
    }
  }

  // KKT of the active set as equalities: [H −N; Nᵀ 0] [x; λ] = [−c; b], N the unsigned normals.
  // Solved whole with full pivoting and one refinement step: near-parallel normals make λ huge and
  // a Schur-complement solve would lose the accuracy the comparison needs.
  void evaluate() {
    const int q = static_cast<int>(chosen_.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n_ + q, n_ + q);
    Eigen::VectorXd rhs(n_ + q);
    K.topLeftCorner(n_, n_) = p_.H;
    rhs.head(n_) = -p_.c;
    for (int i = 0; i < q; ++i) {
      const int k = chosen_[i];
      K.block(0, n_ + i, n_, 1) = -normals_.col(k);
      K.block(n_ + i, 0, 1, n_) = normals_.col(k).transpose();
      rhs[n_ + i] = signs_[i] < 0 ? upper_[k] : lower_[k];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    lu.setThreshold(1e-10);
    if (!lu.isInvertible()) return;  // dependent normals: another set covers this point
    Eigen::VectorXd solution = lu.solve(rhs);
    solution += lu.solve(rhs - K * solution);
    const Eigen::VectorXd x = solution.head(n_);
    const Eigen::VectorXd lambda = solution.tail(q);
    for (int i = 0; i < q; ++i)
      if (signs_[i] * lambda[i] < -1e-9) return;  // wrong-signed inequality multiplier
    const Eigen::VectorXd values = normals_.transpose() * x;
    for (int k = 0; k < total_; ++k) {
      if (values[k] < lower_[k] - 1e-9 * (1 + std::abs(lower_[k]))) return;
      if (values[k] > upper_[k] + 1e-9 * (1 + std::abs(upper_[k]))) return;
    }
    found_ = x;
  }

  const Problem& p_;
  int n_, total_;
  Eigen::MatrixXd normals_;
  Eigen::VectorXd lower_, upper_;
  std::vector<int> chosen_;
  std::vector<double> signs_;  // +1 lower, −1 upper, 0 equality
  std::optional<Eigen::VectorXd> found_;
};

struct Tally {
  int feasible = 0;
  int infeasible = 0;
};

void checkAgainstOracle(std::uint64_t seed, const GeneratorOptions& generator, Tally& tally, bool warmFromRandomSet) {
  std::mt19937_64 rng(seed);
  const int n = uniformInt(rng, 1, 6);
  const int m = uniformInt(rng, 0, 8);
  GeneratorOptions options = generator;
  options.diagonalHessian = seed % 3 == 0;
  const Problem p = randomProblem(rng, n, m, options);
  std::vector<ActiveSide> warm;
  if (warmFromRandomSet) {
    for (int k = 0; k < n + m; ++k) warm.push_back(static_cast<ActiveSide>(uniformInt(rng, 0, 3)));
  }
  INFO("seed " << seed << ", n " << n << ", m " << m);

  Solver solver;
  Result result;
  solve(solver, p, result, warm);
  const std::optional<Eigen::VectorXd> expected = Oracle(p).solve();
  if (expected) {
    ++tally.feasible;
    REQUIRE(toString(result.status()) == std::string("optimal"));
    const double scale = std::max(1.0, expected->lpNorm<Eigen::Infinity>());
    INFO("solver " << result.x().transpose() << "\noracle " << expected->transpose());
    REQUIRE((result.x() - *expected).lpNorm<Eigen::Infinity>() <= 1e-9 * scale);
    const KktResiduals kkt = residuals(p, result);
    INFO("stationarity " << kkt.stationarity << " primal " << kkt.primal << " dual " << kkt.dual << " complementarity "
                         << kkt.complementarity);
    // Residuals scale with the multipliers (complementarity is multiplier × slack), which nearly
    // parallel rows can make huge.
    const double multiplierScale = std::max(
        {1.0, result.boundMultipliers().lpNorm<Eigen::Infinity>(), result.rowMultipliers().lpNorm<Eigen::Infinity>()});
    REQUIRE(kkt.max() <= 1e-8 * scale * multiplierScale);
  } else {
    ++tally.infeasible;
    REQUIRE(toString(result.status()) == std::string("infeasible"));
    // The reported conflict must itself be infeasible.
    REQUIRE(!result.conflicting().empty());
    const Problem conflict = restrictedTo(p, result.conflicting());
    REQUIRE_FALSE(Oracle(conflict).solve().has_value());
  }
}

// Under a sanitizer every fourth random problem: the brute-force oracle is ten times slower there.
constexpr int kSeedStride = dcgplan::test::kInstrumented ? 4 : 1;

}  // namespace

TEST_CASE("small random problems match the brute-force oracle", "[qp][oracle]") {
  Tally tally;
  GeneratorOptions feasible;
  for (std::uint64_t seed = 1000; seed < 4000; seed += kSeedStride) checkAgainstOracle(seed, feasible, tally, false);
  CHECK(tally.feasible == 3000 / kSeedStride);
}

TEST_CASE("small problems without a known feasible point: optimum or infeasible as the oracle says", "[qp][oracle]") {
  Tally tally;
  GeneratorOptions anywhere;
  anywhere.guaranteeFeasible = false;
  for (std::uint64_t seed = 5000; seed < 7000; seed += kSeedStride) checkAgainstOracle(seed, anywhere, tally, false);
  // Both outcomes must be well represented for the test to mean something.
  CHECK(tally.feasible > 200 / kSeedStride);
  CHECK(tally.infeasible > 200 / kSeedStride);
}

TEST_CASE("small problems warm-started from random active sets match the oracle", "[qp][oracle]") {
  Tally tally;
  GeneratorOptions anywhere;
  anywhere.guaranteeFeasible = false;
  for (std::uint64_t seed = 8000; seed < 10000; seed += kSeedStride) checkAgainstOracle(seed, anywhere, tally, true);
  CHECK(tally.feasible > 200 / kSeedStride);
  CHECK(tally.infeasible > 200 / kSeedStride);
}

}  // namespace dcgplan::qp::test
