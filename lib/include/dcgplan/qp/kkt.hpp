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

KktResiduals kktResiduals(const Eigen::Ref<const Eigen::MatrixXd>& H,
                          const Eigen::Ref<const Eigen::VectorXd>& c,
                          const Eigen::Ref<const Eigen::MatrixXd>& A,
                          const Eigen::Ref<const Eigen::VectorXd>& lA,
                          const Eigen::Ref<const Eigen::VectorXd>& uA,
                          const Eigen::Ref<const Eigen::VectorXd>& lb,
                          const Eigen::Ref<const Eigen::VectorXd>& ub,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& boundMultipliers,
                          const Eigen::Ref<const Eigen::VectorXd>& rowMultipliers);

}  // namespace dcgplan::qp
