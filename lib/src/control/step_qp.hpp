#pragma once
// The QP a controller solves at each control step, as the constraint models fill it.

#include <Eigen/Core>
#include <limits>

namespace dcgplan::control {

// The QP of one control step in the joint accelerations u (the first J variables) and the slacks:
// rows lA <= A [u; s] <= uA, bounds lb <= [u; s] <= ub.
struct StepQp {
  int joints = 0;     // J
  int variables = 0;  // J + all slacks
  Eigen::MatrixXd A;
  Eigen::VectorXd lA, uA, lb, ub;
  int rows = 0;

  // Starts a step: no rows, free slacks (the models bound what they need).
  void begin() {
    rows = 0;
    lb.tail(variables - joints).setConstant(-std::numeric_limits<double>::infinity());
    ub.tail(variables - joints).setConstant(std::numeric_limits<double>::infinity());
  }

  // A new zero row; the storage grows (doubling) only until it fits the largest step.
  int addRow() {
    if (rows >= A.rows()) {
      A.conservativeResize(A.rows() * 2, variables);
      lA.conservativeResize(A.rows());
      uA.conservativeResize(A.rows());
    }
    if (lA.size() < A.rows()) {
      lA.resize(A.rows());
      uA.resize(A.rows());
    }
    A.row(rows).setZero();
    return rows++;
  }

  // Sizes the buffers for `n` variables (keeps them when they fit).
  void resize(int joint_count, int n) {
    joints = joint_count;
    variables = n;
    if (A.cols() != n) A.resize(64, n);
    lb.resize(n);
    ub.resize(n);
  }
};

}  // namespace dcgplan::control
