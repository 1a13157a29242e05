#include "random.hpp"

#include <algorithm>

namespace dcgplan::control {

using namespace tuning;

RandomLaw::RandomLaw(const System& system, const State& start, const Eigen::VectorXd& target_q)
    : target_q_(target_q), profile_start_(start.t), stall_(kStallWindow, kStallShrink, start.t) {
  if (system.scenario().controller.random_motion == RandomMotion::kTimed)
    profile_.emplace(start.q, target_q, kProfileVelocityFraction * system.velocityLimit(),
                     kProfileAccelerationFraction * system.accelerationLimit());
}

void RandomLaw::reference(const StepContext& context, Eigen::VectorXd& u_ref) {
  const State& state = context.state;
  if (profile_) {
    profile_->at(state.t - profile_start_, point_);
    u_ref = point_.qdd + kJointKp * (point_.q - state.q) + kJointKd * (point_.qd - state.qd);
    return;
  }
  const double limit = context.params.random_max_error > 0 ? context.params.random_max_error : INFINITY;
  for (Eigen::Index i = 0; i < u_ref.size(); ++i) {
    const double error = std::clamp(target_q_[i] - state.q[i], -limit, limit);
    u_ref[i] = kPullKp * error - kPullKd * state.qd[i];
  }
}

std::optional<Outcome> RandomLaw::end(const StepContext& context, State&) {
  const State& state = context.state;
  const double error = (target_q_ - state.q).cwiseAbs().maxCoeff();
  const double converged_error = profile_ ? kConvergedJointError : kPullConvergedJointError;
  const double converged_velocity = profile_ ? kConvergedJointVelocity : kPullConvergedJointVelocity;
  if (error < converged_error && state.qd.cwiseAbs().maxCoeff() < converged_velocity) return Outcome::kConverged;
  if (!stall_.progress(state.t, error)) return Outcome::kStalled;
  return std::nullopt;
}

}  // namespace dcgplan::control
