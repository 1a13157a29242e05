#include "transition.hpp"

namespace dcgplan::control {

using namespace tuning;

TransitionLaw::TransitionLaw(const System& system, const State& start, const TargetConstraint& target,
                             ConstraintData& target_data)
    : target_(target), target_data_(target_data), finger_setpoint_(Eigen::VectorXd::Zero(system.numJoints())),
      hopeless_(kHopelessWindow, kHopelessShrink, start.t) {}

void TransitionLaw::reference(const StepContext& context, Eigen::VectorXd& u_ref) {
  const State& state = context.state;
  u_ref = -kTransitionDamping * state.qd;
  if (!context.system.movingFingers()) return;
  // Moving fingers: the PD pull towards where the mode and the target's phase send them.
  context.system.holdFingers(state.mode, state.grasp, finger_setpoint_);
  target_.moveFingers(context, target_data_, finger_setpoint_);
  for (int i : context.system.fingerCoordinates())
    u_ref[i] = kPullKp * (finger_setpoint_[i] - state.q[i]) - kPullKd * state.qd[i];
}

std::optional<Outcome> TransitionLaw::end(const StepContext& context, State& state) {
  const TargetAssessment assessment = target_.assess(context, target_data_);
  switch (assessment.status) {
    case TargetAssessment::Status::kRestarted:
      hopeless_.restart(state.t);  // the next phase's residual starts a new window at the next step
      return std::nullopt;
    case TargetAssessment::Status::kReached: target_.enter(context, state); return Outcome::kSwitched;
    case TargetAssessment::Status::kApproaching: break;
  }
  if (context.params.fail_fast && !hopeless_.progress(state.t, assessment.residual)) return Outcome::kHopeless;
  return std::nullopt;
}

}  // namespace dcgplan::control
