#pragma once
// The random controller's law (docs/planner.md, "Random motions"): the reference input tracks a
// timed line to the target configuration at fractions of the limits (the line's acceleration plus
// PD on the tracking error), or, with controller.random_motion: pull, a clamped PD pull towards
// it. It ends converged at the target, or stalled when the largest joint error stops falling.

#include "../joint_profile.hpp"
#include "control_law.hpp"

namespace dcgplan::control {

class RandomLaw final : public ControlLaw {
 public:
  RandomLaw(const System& system, const State& start, const Eigen::VectorXd& target_q);

  void reference(const StepContext& context, Eigen::VectorXd& u_ref) override;
  std::optional<Outcome> end(const StepContext& context, State& state) override;

 private:
  const Eigen::VectorXd& target_q_;
  std::optional<JointProfile> profile_;  // the timed line (random_motion: timed)
  double profile_start_;
  JointProfile::Point point_;  // the line's point this step
  ProgressWindow stall_;
};

}  // namespace dcgplan::control
