#include "joint_limits.hpp"

#include <algorithm>
#include <cmath>

namespace dcgplan::control {

using namespace tuning;

std::unique_ptr<ConstraintData> JointLimits::createData(const System&) const {
  return std::make_unique<JointLimitsData>();
}

std::optional<Outcome> JointLimits::violation(const StepContext& context, const ConstraintData&) const {
  const System& system = context.system;
  const Eigen::VectorXd& q = context.state.q;
  for (int i = 0; i < system.numJoints(); ++i)
    if (q[i] < system.positionLower()[i] - 1e-9 || q[i] > system.positionUpper()[i] + 1e-9) return Outcome::kLimit;
  return std::nullopt;
}

void JointLimits::addToQp(const StepContext& context, ConstraintData&, StepQp& qp) const {
  const System& system = context.system;
  const Eigen::VectorXd& lower = system.positionLower();
  const Eigen::VectorXd& upper = system.positionUpper();
  const Eigen::VectorXd& vmax = system.velocityLimit();
  const Eigen::VectorXd& amax = system.accelerationLimit();
  const Eigen::VectorXd& margin = system.limitMargin();
  const double dt = context.params.dt;
  for (int i = 0; i < qp.joints; ++i) {
    const double q = context.state.q[i], qd = context.state.qd[i];
    // Braking: the velocity towards a position limit stays below what can still be stopped
    // within the remaining range at a fraction of the acceleration limit, counting the range
    // this step covers before the braking starts (the step moves by dt (qd + v) / 2): so even a
    // margin smaller than a step's travel (a finger's) is not overrun.
    const double brake = kBrakingFraction * amax[i];
    const auto stoppable = [&](double room, double towards) {
      const double left = room - 0.5 * dt * towards;
      if (left <= 0.0) return 0.0;
      return std::sqrt(0.25 * brake * brake * dt * dt + 2.0 * brake * left) - 0.5 * brake * dt;
    };
    const double v_up = std::min(vmax[i], stoppable(std::max(0.0, upper[i] - margin[i] - q), qd));
    const double v_down = std::min(vmax[i], stoppable(std::max(0.0, q - (lower[i] + margin[i])), -qd));
    double lo = std::max(-amax[i], (-v_down - qd) / dt);
    double hi = std::min(amax[i], (v_up - qd) / dt);
    lo = std::min(lo, amax[i]);   // never ask for more than the actuator can give:
    hi = std::max(hi, -amax[i]);  // the acceleration limit wins over the velocity bound
    if (lo > hi) lo = hi = (lo + hi) / 2.0;
    qp.lb[i] = lo;
    qp.ub[i] = hi;
  }
}

}  // namespace dcgplan::control
