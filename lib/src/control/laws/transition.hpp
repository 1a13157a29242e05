#pragma once
// The transition controller's law (docs/planner.md, "Transitions"): the reference input damps the
// joints (the target constraint's rows steer) and pulls moving fingers to where the mode and the
// target's phase send them. It ends switched when the target constraint is reached, or, with
// controller.fail_fast, hopeless when its residual stops falling.

#include "control_law.hpp"

namespace dcgplan::control {

class TransitionLaw final : public ControlLaw {
 public:
  TransitionLaw(const System& system, const State& start, const TargetConstraint& target, ConstraintData& target_data);

  void reference(const StepContext& context, Eigen::VectorXd& u_ref) override;
  std::optional<Outcome> end(const StepContext& context, State& state) override;

 private:
  const TargetConstraint& target_;
  ConstraintData& target_data_;
  Eigen::VectorXd finger_setpoint_;  // where moving fingers are sent this step (their entries only)
  ProgressWindow hopeless_;
};

}  // namespace dcgplan::control
