// Solver behaviour beyond the oracle: larger problems, infeasibility, special structures, warm
// starts, degenerate input and invalid input.

#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "qp_test_problems.hpp"

namespace dcgplan::qp::test {
namespace {

Problem boundsOnly(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::VectorXd& lb,
                   const Eigen::VectorXd& ub) {
  Problem p;
  p.H = H;
  p.c = c;
  p.A.resize(0, H.rows());
  p.lA.resize(0);
  p.uA.resize(0);
  p.lb = lb;
  p.ub = ub;
  return p;
}

Problem unbounded(const Eigen::MatrixXd& H, const Eigen::VectorXd& c, const Eigen::MatrixXd& A,
                  const Eigen::VectorXd& lA, const Eigen::VectorXd& uA) {
  Problem p;
  p.H = H;
  p.c = c;
  p.A = A;
  p.lA = lA;
  p.uA = uA;
  p.lb = Eigen::VectorXd::Constant(H.rows(), -kInf);
  p.ub = Eigen::VectorXd::Constant(H.rows(), kInf);
  return p;
}

void requireOptimalWithKkt(const Problem& p, const Result& r, double tolerance = 1e-8) {
  REQUIRE(toString(r.status()) == std::string("optimal"));
  const KktResiduals kkt = residuals(p, r);
  INFO("stationarity " << kkt.stationarity << " primal " << kkt.primal << " dual " << kkt.dual << " complementarity "
                       << kkt.complementarity);
  REQUIRE(kkt.max() <= tolerance);
}

Eigen::VectorXd cold(const Problem& p) {
  Solver solver;
  Result result;
  solve(solver, p, result);
  REQUIRE(result.status() == Status::kOptimal);
  return result.x();
}

}  // namespace

TEST_CASE("larger random problems satisfy the KKT conditions", "[qp]") {
  GeneratorOptions options;
  options.wildRowScales = false;  // the residuals are absolute: keep multipliers O(1)
  int totalIterations = 0;
  for (std::uint64_t seed = 100; seed < 400; ++seed) {
    std::mt19937_64 rng(seed);
    const int n = uniformInt(rng, 20, 40);
    const int m = uniformInt(rng, 40, 80);
    options.diagonalHessian = seed % 2 == 0;
    const Problem p = randomProblem(rng, n, m, options);
    INFO("seed " << seed << ", n " << n << ", m " << m);
    Solver solver;
    Result result;
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    totalIterations += result.iterations();
    // Inactive constraints carry zero multipliers; active ones hold with equality.
    for (int k = 0; k < n + m; ++k) {
      const double z = k < n ? result.boundMultipliers()[k] : result.rowMultipliers()[k - n];
      if (result.activeSet()[k] == ActiveSide::kInactive) REQUIRE(z == 0.0);
    }
  }
  CHECK(totalIterations > 300);  // the problems do exercise the active-set machinery
}

TEST_CASE("infeasible problems are reported infeasible with a conflicting subset", "[qp]") {
  Solver solver;
  Result result;

  SECTION("a row beyond what the bounds allow") {
    // x0 + x1 ≥ 3 with x ≤ 1.
    Problem p = boundsOnly(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(-kInf),
                           Eigen::Vector2d::Constant(1.0));
    p.A = Eigen::RowVector2d(1.0, 1.0);
    p.lA = Eigen::VectorXd::Constant(1, 3.0);
    p.uA = Eigen::VectorXd::Constant(1, kInf);
    REQUIRE(solve(solver, p, result) == Status::kInfeasible);
    CHECK(result.conflicting() == std::vector<int>{0, 1, 2});
  }
  SECTION("parallel contradicting equalities") {
    Problem p = unbounded(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, -1.0),
                          (Eigen::Matrix2d() << 1.0, 1.0, 2.0, 2.0).finished(), Eigen::Vector2d(1.0, 3.0),
                          Eigen::Vector2d(1.0, 3.0));
    REQUIRE(solve(solver, p, result) == Status::kInfeasible);
    CHECK(result.conflicting() == std::vector<int>{2, 3});
  }
  SECTION("crossed bounds") {
    Problem p = boundsOnly(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0, 2.0),
                           Eigen::Vector2d(1.0, 1.0));
    REQUIRE(solve(solver, p, result) == Status::kInfeasible);
    CHECK(result.conflicting() == std::vector<int>{1});
    p.lb = Eigen::Vector2d(kInf, 0.0);  // x0 ≥ +inf
    p.ub = Eigen::Vector2d(kInf, 1.0);
    REQUIRE(solve(solver, p, result) == Status::kInfeasible);
    CHECK(result.conflicting() == std::vector<int>{0});
  }
  SECTION("a zero row whose bounds exclude zero") {
    Problem p = unbounded(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), Eigen::RowVector2d::Zero(),
                          Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, kInf));
    REQUIRE(solve(solver, p, result) == Status::kInfeasible);
    CHECK(result.conflicting() == std::vector<int>{2});
  }
  SECTION("random problems with a planted Farkas certificate") {
    // With wild row scales a planted certificate can hinge on a row of norm 1e-4 inside a sum of
    // rows of norm 1: nearly dependent normals. There the solver may give up (numerical failure),
    // but it must never claim an optimum.
    int failures = 0;
    for (bool wild : {false, true})
      for (std::uint64_t seed = 1; seed <= 200; ++seed) {
        std::mt19937_64 rng(seed);
        const int n = uniformInt(rng, 3, 20);
        const int m = uniformInt(rng, 5, 30);
        GeneratorOptions options;
        options.wildRowScales = wild;
        Problem p = randomProblem(rng, n, m, options);
        // Rows 0..k-1 at their lower sides imply Σ λᵢ aᵢᵀx ≥ Σ λᵢ lᵢ; the last row demands less.
        const int k = uniformInt(rng, 1, std::min(n, m - 1));
        Eigen::RowVectorXd combined = Eigen::RowVectorXd::Zero(n);
        double implied = 0.0;
        for (int i = 0; i < k; ++i) {
          const double lambda = uniform(rng, 0.1, 2.0);
          if (!std::isfinite(p.lA[i])) p.lA[i] = std::isfinite(p.uA[i]) ? p.uA[i] - 1.0 : -1.0;
          combined += lambda * p.A.row(i);
          implied += lambda * p.lA[i];
        }
        p.A.row(m - 1) = combined;
        p.lA[m - 1] = -kInf;
        p.uA[m - 1] = implied - uniform(rng, 0.01, 1.0);
        INFO("seed " << seed << (wild ? ", wild row scales" : ""));
        Solver fresh;
        const Status status = solve(fresh, p, result);
        if (wild && status == Status::kNumericalFailure) {
          ++failures;
          continue;
        }
        REQUIRE(status == Status::kInfeasible);
        // The conflict, on its own, is infeasible too.
        Result sub;
        Solver other;
        const Status subStatus = solve(other, restrictedTo(p, result.conflicting()), sub);
        if (wild && subStatus == Status::kNumericalFailure) {
          ++failures;
          continue;
        }
        REQUIRE(subStatus == Status::kInfeasible);
      }
    CHECK(failures <= 4);
  }
}

TEST_CASE("equality-only problems match the KKT linear system", "[qp]") {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    const int n = uniformInt(rng, 2, 30);
    const int m = uniformInt(rng, 1, n);
    const Eigen::MatrixXd H = randomSpd(rng, n);
    const Eigen::VectorXd c = gaussian(rng, n, 1);
    const Eigen::MatrixXd A = gaussian(rng, m, n);
    const Eigen::VectorXd b = gaussian(rng, m, 1);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K << H, -A.transpose(), A, Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd rhs(n + m);
    rhs << -c, b;
    const Eigen::VectorXd expected = K.fullPivLu().solve(rhs);

    const Problem p = unbounded(H, c, A, b, b);
    Solver solver;
    Result result;
    INFO("seed " << seed);
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    CHECK((result.x() - expected.head(n)).lpNorm<Eigen::Infinity>() <= 1e-9);
    CHECK((result.rowMultipliers() - expected.tail(m)).lpNorm<Eigen::Infinity>() <= 1e-8);
    CHECK(result.iterations() == 0);  // equalities enter with the initial factorisation
    for (int j = 0; j < m; ++j) CHECK(result.activeSet()[n + j] == ActiveSide::kEquality);
  }
}

TEST_CASE("bounds-only problems with a diagonal Hessian are clamped minimisers", "[qp]") {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    const int n = uniformInt(rng, 1, 40);
    const Eigen::VectorXd h = Eigen::VectorXd::NullaryExpr(n, [&] { return uniform(rng, 0.1, 10.0); });
    const Eigen::VectorXd c = 3.0 * gaussian(rng, n, 1);
    Eigen::VectorXd lb(n), ub(n);
    for (int i = 0; i < n; ++i) randomSides(rng, uniform(rng, -1.0, 1.0), true, lb[i], ub[i]);
    const Problem p = boundsOnly(h.asDiagonal(), c, lb, ub);
    Solver solver;
    Result result;
    INFO("seed " << seed);
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    const Eigen::VectorXd expected = (-c.cwiseQuotient(h)).cwiseMax(lb).cwiseMin(ub);
    CHECK((result.x() - expected).lpNorm<Eigen::Infinity>() <= 1e-12);
  }
}

TEST_CASE("bounds-only problems with a dense Hessian satisfy KKT", "[qp]") {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    const int n = uniformInt(rng, 1, 40);
    const Problem p = randomProblem(rng, n, 0);
    Solver solver;
    Result result;
    INFO("seed " << seed);
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
  }
}

TEST_CASE("warm starts from the right, stale or wrong active set reach the cold optimum", "[qp]") {
  GeneratorOptions options;
  options.wildRowScales = false;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    const int n = uniformInt(rng, 5, 30);
    const int m = uniformInt(rng, 5, 60);
    options.diagonalHessian = seed % 2 == 0;
    const Problem p = randomProblem(rng, n, m, options);
    INFO("seed " << seed << ", n " << n << ", m " << m);
    Solver solver;
    Result first;
    solve(solver, p, first);
    REQUIRE(first.status() == Status::kOptimal);

    SECTION("the optimal active set: no further iterations") {
      Result again;
      solve(solver, p, again, first.activeSet());
      requireOptimalWithKkt(p, again);
      CHECK((again.x() - first.x()).lpNorm<Eigen::Infinity>() <= 1e-9);
      CHECK(again.iterations() == 0);
    }
    SECTION("the active set of a perturbed problem (a previous control step)") {
      Problem next = p;
      next.c += 0.05 * gaussian(rng, n, 1);
      next.A += 0.02 * gaussian(rng, m, n);
      for (int j = 0; j < m; ++j) {
        const double shift = 0.05 * uniform(rng, -1.0, 1.0);
        if (next.lA[j] == next.uA[j]) {
          next.lA[j] += shift;
          next.uA[j] += shift;
        } else {
          next.lA[j] += shift;
        }
      }
      Solver coldSolver;
      Result coldResult;
      const Status coldStatus = solve(coldSolver, next, coldResult);
      Result warm;
      REQUIRE(solve(solver, next, warm, first.activeSet()) == coldStatus);
      if (coldStatus == Status::kOptimal) {
        requireOptimalWithKkt(next, warm);
        CHECK((warm.x() - coldResult.x()).lpNorm<Eigen::Infinity>() <= 1e-9);
      }
    }
    SECTION("random active sets, including impossible sides") {
      for (int trial = 0; trial < 5; ++trial) {
        std::vector<ActiveSide> garbage(n + m);
        for (auto& side : garbage) side = static_cast<ActiveSide>(uniformInt(rng, 0, 3));
        Result warm;
        solve(solver, p, warm, garbage);
        requireOptimalWithKkt(p, warm);
        CHECK((warm.x() - first.x()).lpNorm<Eigen::Infinity>() <= 1e-9);
      }
    }
    SECTION("every constraint claimed active on its lower side, then on its upper side") {
      for (ActiveSide side : {ActiveSide::kLower, ActiveSide::kUpper}) {
        std::vector<ActiveSide> all(n + m, side);
        Result warm;
        solve(solver, p, warm, all);
        requireOptimalWithKkt(p, warm);
        CHECK((warm.x() - first.x()).lpNorm<Eigen::Infinity>() <= 1e-9);
      }
    }
    SECTION("a warm start of the wrong size is ignored") {
      std::vector<ActiveSide> wrongSize(n + m + 1, ActiveSide::kLower);
      Result warm;
      solve(solver, p, warm, wrongSize);
      CHECK((warm.x() - first.x()).lpNorm<Eigen::Infinity>() == 0.0);
    }
  }
}

TEST_CASE("degenerate input", "[qp]") {
  Solver solver;
  Result result;
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();

  SECTION("duplicated, scaled and negated copies of an active row") {
    // min ½‖x − (2, 2)‖² s.t. x0 + x1 ≤ 2, stated four times in different forms.
    Eigen::MatrixXd A(4, 2);
    A << 1, 1, 1, 1, -3, -3, 1e-5, 1e-5;
    const Eigen::Vector4d lA(-kInf, -kInf, -6.0, -kInf);
    const Eigen::Vector4d uA(2.0, 2.0, kInf, 2e-5);
    const Problem p = unbounded(I, Eigen::Vector2d(-2.0, -2.0), A, lA, uA);
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    CHECK((result.x() - Eigen::Vector2d(1.0, 1.0)).norm() <= 1e-12);
    // The multipliers are not unique, but they must add up: Σ zⱼ aⱼ = −(x − (2, 2)).
    CHECK((A.transpose() * result.rowMultipliers() - Eigen::Vector2d(-1.0, -1.0)).norm() <= 1e-12);
  }
  SECTION("two opposite inequalities forming an equality, and redundant equalities") {
    Eigen::MatrixXd A(4, 3);
    A << 1, 1, 0,   // x0 + x1 ≥ 1
        -1, -1, 0,  // x0 + x1 ≤ 1
        0, 1, 1,    // x1 + x2 = 2
        1, 2, 1;    // sum of the above: x0 + 2 x1 + x2 = 3 (consistent, dependent)
    const Eigen::Vector4d lA(1.0, -kInf, 2.0, 3.0);
    const Eigen::Vector4d uA(kInf, -1.0, 2.0, 3.0);
    const Problem p = unbounded(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), A, lA, uA);
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    // Minimum norm point on {x0 + x1 = 1, x1 + x2 = 2}: x = (0, 1, 1).
    CHECK((result.x() - Eigen::Vector3d(0.0, 1.0, 1.0)).norm() <= 1e-12);
  }
  SECTION("fixed variables (lb == ub) mixed with free ones") {
    const Problem p = boundsOnly(Eigen::Matrix3d::Identity() * 2.0, Eigen::Vector3d(1.0, 1.0, 1.0),
                                 Eigen::Vector3d(0.5, -kInf, -1.0), Eigen::Vector3d(0.5, kInf, 1.0));
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    CHECK((result.x() - Eigen::Vector3d(0.5, -0.5, -0.5)).norm() <= 1e-14);
    CHECK(result.activeSet()[0] == ActiveSide::kEquality);
    CHECK(result.boundMultipliers()[0] == Approx(2.0));
  }
  SECTION("constraints active at the unconstrained minimum (zero multipliers)") {
    // The unconstrained minimum (1, 1) lies on x0 ≤ 1, x1 ≤ 1, x0 + x1 ≤ 2 and x0 − x1 = 0.
    Eigen::MatrixXd A(2, 2);
    A << 1, 1, 1, -1;
    const Problem p = [&] {
      Problem q =
          boundsOnly(I, Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d::Constant(-kInf), Eigen::Vector2d::Constant(1.0));
      q.A = A;
      q.lA = Eigen::Vector2d(-kInf, 0.0);
      q.uA = Eigen::Vector2d(2.0, 0.0);
      return q;
    }();
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    CHECK((result.x() - Eigen::Vector2d(1.0, 1.0)).norm() <= 1e-14);
    // Also from a warm start claiming all of them active.
    std::vector<ActiveSide> all{ActiveSide::kUpper, ActiveSide::kUpper, ActiveSide::kUpper, ActiveSide::kEquality};
    solve(solver, p, result, all);
    requireOptimalWithKkt(p, result);
    CHECK((result.x() - Eigen::Vector2d(1.0, 1.0)).norm() <= 1e-14);
  }
  SECTION("rows scaled from 1e-8 to 1e8 give the same solution as unit rows") {
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
      std::mt19937_64 rng(seed);
      GeneratorOptions options;
      options.wildRowScales = false;
      const int n = uniformInt(rng, 5, 20);
      const int m = uniformInt(rng, 5, 40);
      const Problem unit = randomProblem(rng, n, m, options);
      Problem scaled = unit;
      for (int j = 0; j < m; ++j) {
        const double s = std::pow(10.0, uniform(rng, -8.0, 8.0));
        scaled.A.row(j) *= s;
        scaled.lA[j] *= s;
        scaled.uA[j] *= s;
      }
      INFO("seed " << seed);
      const Eigen::VectorXd expected = cold(unit);
      Result r;
      Solver s;
      solve(s, scaled, r);
      REQUIRE(r.status() == Status::kOptimal);
      CHECK((r.x() - expected).lpNorm<Eigen::Infinity>() <= 1e-9);
    }
  }
  SECTION("a zero row with bounds containing zero is ignored") {
    const Problem p = unbounded(I, Eigen::Vector2d(1.0, 2.0), Eigen::RowVector2d::Zero(),
                                Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 0.0));
    solve(solver, p, result);
    requireOptimalWithKkt(p, result);
    CHECK((result.x() - Eigen::Vector2d(-1.0, -2.0)).norm() <= 1e-14);
  }
  SECTION("no variables") {
    Solver empty(0, 0);
    REQUIRE(empty.setHessian(Eigen::MatrixXd(0, 0)));
    const Eigen::VectorXd none(0);
    REQUIRE(empty.solve(none, Eigen::MatrixXd(0, 0), none, none, none, none, result) == Status::kOptimal);
  }
}

TEST_CASE("the Hessian factor is reused across solves and can be replaced", "[qp]") {
  std::mt19937_64 rng(7);
  const Problem p = randomProblem(rng, 10, 15);
  Solver solver(10, 15);
  REQUIRE(solver.setHessian(p.H));
  Result a;
  solver.solve(p.c, p.A, p.lA, p.uA, p.lb, p.ub, a);
  requireOptimalWithKkt(p, a);
  Problem q = p;
  q.c = gaussian(rng, 10, 1);
  Result b;
  solver.solve(q.c, q.A, q.lA, q.uA, q.lb, q.ub, b);  // same H, new linear term
  requireOptimalWithKkt(q, b);
  q.H = randomSpd(rng, 10);
  REQUIRE(solver.setHessian(q.H));
  solver.solve(q.c, q.A, q.lA, q.uA, q.lb, q.ub, b, a.activeSet());
  requireOptimalWithKkt(q, b);
  // Fewer rows than the workspace holds.
  Result c;
  solver.solve(q.c, q.A.topRows(5), q.lA.head(5), q.uA.head(5), q.lb, q.ub, c);
  Problem five = q;
  five.A = q.A.topRows(5);
  five.lA = q.lA.head(5);
  five.uA = q.uA.head(5);
  requireOptimalWithKkt(five, c);
}

TEST_CASE("invalid input and limits are reported, never thrown", "[qp]") {
  Solver solver(2, 1);
  Result result;
  const Eigen::Vector2d c(1.0, 1.0), lb(-1.0, -1.0), ub(1.0, 1.0);
  const Eigen::RowVector2d A(1.0, 0.0);
  const Eigen::VectorXd lA = Eigen::VectorXd::Constant(1, -1.0), uA = Eigen::VectorXd::Constant(1, 1.0);

  CHECK(solver.solve(c, A, lA, uA, lb, ub, result) == Status::kInvalidInput);            // no Hessian yet
  CHECK_FALSE(solver.setHessian((Eigen::Matrix2d() << 1.0, 2.0, 2.0, 1.0).finished()));  // indefinite
  CHECK_FALSE(solver.hasHessian());
  CHECK(solver.solve(c, A, lA, uA, lb, ub, result) == Status::kInvalidInput);
  REQUIRE(solver.setHessian(Eigen::Matrix2d::Identity()));
  CHECK(solver.solve(Eigen::Vector3d::Zero(), A, lA, uA, lb, ub, result) == Status::kInvalidInput);
  CHECK(solver.solve(c, A, lA, uA, lb, Eigen::Vector3d::Zero(), result) == Status::kInvalidInput);
  CHECK(solver.solve(Eigen::Vector2d(std::nan(""), 0.0), A, lA, uA, lb, ub, result) == Status::kInvalidInput);
  CHECK(solver.solve(c, A, lA, uA, Eigen::Vector2d(std::nan(""), 0.0), ub, result) == Status::kInvalidInput);
  CHECK(solver.solve(c, A, lA, uA, lb, ub, result) == Status::kOptimal);

  std::mt19937_64 rng(3);
  const Problem p = randomProblem(rng, 20, 40);
  Solver limited;
  limited.options().maxIterations = 1;
  Result r;
  const Status status = solve(limited, p, r);
  REQUIRE(r.iterations() > 0);  // the problem needs more than one change
  CHECK(status == Status::kIterationLimit);
}

}  // namespace dcgplan::qp::test
