// Solves after warm-up must not touch the heap (operator new and malloc, which Eigen calls
// directly, are both counted: tests/common/allocation_counter.hpp).

#include <catch2/catch.hpp>

#include <vector>

#include "allocation_counter.hpp"
#include "qp_test_problems.hpp"

namespace dcgplan::qp::test {

TEST_CASE("the counters see allocations", "[qp][allocation]") {
  long allocations = 0;
  {
    const testing::AllocationCounter counter;
    auto* vector = new std::vector<int>(10);
    Eigen::VectorXd eigen(100);
    eigen.setZero();
    allocations = counter.count();
    delete vector;
  }
  CHECK(allocations >= 3);  // the vector object, its buffer, Eigen's buffer (malloc)
}

TEST_CASE("solves of a fixed size do not allocate after the first", "[qp][allocation]") {
  std::mt19937_64 rng(11);
  const int n = 20, m = 40;
  std::vector<Problem> problems;
  for (int i = 0; i < 50; ++i) problems.push_back(randomProblem(rng, n, m));
  Solver solver(n, m);
  REQUIRE(solver.setHessian(problems[0].H));
  Result result;
  solver.solve(problems[0].c, problems[0].A, problems[0].lA, problems[0].uA, problems[0].lb, problems[0].ub,
               result);  // warm-up: sizes the result
  std::vector<ActiveSide> warm = result.activeSet();

  int infeasible = 0, optimal = 0, warmIterations = 0;
  const testing::AllocationCounter counter;
  for (int round = 0; round < 3; ++round) {
    for (const Problem& p : problems) {
      // Cold, then warm from the previous problem's active set (same H throughout: the factor is
      // reused; round 2 also refactorises, which must not allocate either).
      if (round == 2) solver.setHessian(p.H);
      solver.solve(p.c, p.A, p.lA, p.uA, p.lb, p.ub, result);
      solver.solve(p.c, p.A, p.lA, p.uA, p.lb, p.ub, result, warm);
      std::copy(result.activeSet().begin(), result.activeSet().end(), warm.begin());
      warmIterations += result.iterations();
      (result.status() == Status::kOptimal ? optimal : infeasible) += 1;
      // Fewer rows than the workspace holds, with a block of A as input.
      solver.solve(p.c, p.A.topRows(30), p.lA.head(30), p.uA.head(30), p.lb, p.ub, result);
      solver.solve(p.c, p.A, p.lA, p.uA, p.lb, p.ub, result);
    }
  }
  CHECK(counter.count() == 0);
  CHECK(optimal > 0);
  CHECK(warmIterations > 0);
}

}  // namespace dcgplan::qp::test
