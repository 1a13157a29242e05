#pragma once
// A controller's law: the reference input the step's QP stays closest to, and the end test. The
// constraint models (../constraints) shape the QP; the law is what tells one controller from
// another. ControllerModel::make picks the law of a Controller, and the simulation runs every law
// the same way, so it knows no controller kind:
//
//   random.hpp      randomController(σ): to a configuration of the same mode; converged or stalled
//   transition.hpp  transitionController(σ, σ'): the target mode's constraint steers; switched
//                   into it, or hopeless when its residual stops falling

#include <cmath>
#include <limits>
#include <optional>

#include "../constraints/constraint_model.hpp"

namespace dcgplan::control {

// An end test's progress check: whether a residual fell below `shrink` times its value one window
// earlier. The first residual of a window is its reference.
class ProgressWindow {
 public:
  ProgressWindow(double window, double shrink, double start_t) : window_(window), shrink_(shrink) { restart(start_t); }

  // A new window starts at `t` (the next residual is its reference).
  void restart(double t) {
    start_t_ = t;
    start_residual_ = std::numeric_limits<double>::infinity();
  }

  // False when, a window after its start, `residual` has not fallen far enough (then a new window starts).
  bool progress(double t, double residual) {
    if (t - start_t_ < window_ - 1e-9) {
      if (!std::isfinite(start_residual_)) start_residual_ = residual;
      return true;
    }
    const bool moving = residual < shrink_ * start_residual_ || residual < 1e-4;
    start_t_ = t;
    start_residual_ = residual;
    return moving;
  }

 private:
  double window_, shrink_;
  double start_t_ = 0.0, start_residual_ = 0.0;
};

// One simulation's law (it keeps what its end test remembers from step to step).
class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // The reference input (J entries) at the evaluated state, after the models' calc.
  virtual void reference(const StepContext& context, Eigen::VectorXd& u_ref) = 0;
  // The outcome that ends the controller at the evaluated state, or nothing to go on. A
  // transition that reaches its target switches `state` (the context's) into the target mode.
  virtual std::optional<Outcome> end(const StepContext& context, State& state) = 0;
};

}  // namespace dcgplan::control
